/// Gmsh MSH reader, ASCII 4.1 and 2.2 (Gmsh reference manual, section "MSH file format"; 2.2 is
/// the "legacy" format of the same section). The file is a sequence of `$Name ... $EndName`
/// sections; inside them the data are free-format numbers, read here as one token stream.
///
///   4.1  $Entities   #points #curves #surfaces #volumes, then per entity its tag, its box (a
///                    point: x y z), its physical tags and (curves and up) its bounding entities
///        $Nodes      #blocks #nodes min max, then per block `dim entity parametric n`, n node
///                    tags, n coordinate triples (each followed by `dim` parametric
///                    coordinates when parametric)
///        $Elements   #blocks #elements min max, then per block `dim entity type n` and n lines
///                    `tag node...`
///   2.2  $Nodes      n, then `tag x y z`
///        $Elements   n, then `tag type #tags tags... node...` (tags[0]: physical, [1]: entity)

#include <algorithm>
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "delmesh/io/error.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "delmesh/io/mesh_writers.hpp"
#include "io/medit_tokens.hpp"
#include "io/mesh_build.hpp"
#include "io/text.hpp"

namespace delmesh::io {

namespace {

/// Nodes per element type, for the types Gmsh numbers 1..15 (0: unknown); type 4 is the
/// 4-node tetrahedron, 11 the 10-node one, 2 and 9 the 3- and 6-node triangles.
int nodes_of_type(long long type) {
  static const int kNodes[] = {0, 2, 3, 4, 4, 8, 6, 5, 3, 6, 9, 10, 27, 18, 14, 1};
  if (type >= 1 && type <= 15) return kNodes[type];
  return 0;
}
/// Dimension of the element types above.
int dim_of_type(long long type) {
  static const int kDim[] = {0, 1, 2, 2, 3, 3, 3, 3, 1, 2, 2, 3, 3, 3, 3, 0};
  return type >= 1 && type <= 15 ? kDim[type] : -1;
}

class MshReader {
 public:
  MshReader(const std::string& path, const std::string& text)
      : path_(path), in_(path, text, false) {}

  TetMesh read(BoundaryFaces* faces) {
    std::string_view token;
    bool have_format = false, have_nodes = false, have_elements = false;
    while (in_.next(token)) {
      if (token.empty() || token[0] != '$')
        in_.fail("expected a section such as $Nodes, got " + detail::quote(token));
      const std::string name(token.substr(1));
      if (name == "MeshFormat") {
        read_format();
        have_format = true;
      } else if (!have_format) {
        in_.fail("expected $MeshFormat first, got " + detail::quote(token));
      } else if (name == "PhysicalNames") {
        read_physical_names();
      } else if (name == "Entities" && version_ == 41) {
        read_entities();
      } else if (name == "Nodes") {
        if (have_nodes) in_.fail("a second $Nodes section");
        version_ == 41 ? read_nodes41() : read_nodes22();
        have_nodes = true;
      } else if (name == "Elements") {
        if (!have_nodes) in_.fail("$Elements before $Nodes");
        if (have_elements) in_.fail("a second $Elements section");
        version_ == 41 ? read_elements41() : read_elements22();
        have_elements = true;
      } else {
        skip_section(name);
        continue;
      }
      expect_end(name);
    }
    if (!have_format) in_.fail("no $MeshFormat section");
    if (!have_elements) in_.fail("no $Elements section");
    if (mesh_.tet_vertices.empty()) in_.fail("the file holds no tetrahedra (element types 4, 11)");
    detail::finish_read_mesh(mesh_);
    if (faces) {
      *faces = std::move(faces_);
      detail::match_boundary_faces(mesh_, *faces);
    }
    return std::move(mesh_);
  }

 private:
  void read_format() {
    const double v = in_.real("the format version");
    const long long file_type = in_.integer("the file type (0: ASCII)");
    in_.count("the data size");
    if (v == 4.1) {
      version_ = 41;
    } else if (v >= 2.0 && v < 3.0) {
      version_ = 22;
    } else {
      in_.fail("expected MSH version 4.1 or 2.2, got " + detail::quote(std::to_string(v)));
    }
    if (file_type != 0)
      in_.fail("binary .msh files are not supported (write them with -format msh41 ascii)");
  }

  void expect_end(const std::string& name) {
    std::string_view t = in_.require("$End" + name);
    if (t != "$End" + name) in_.fail("expected $End" + name + ", got " + detail::quote(t));
  }

  void skip_section(const std::string& name) {
    std::string_view t;
    const std::string end = "$End" + name;
    while (in_.next(t))
      if (t == end) return;
    in_.fail("unexpected end of file, expected " + end);
  }

  /// `dim tag "name with spaces"`: the name is kept for region_N / boundary_N.
  void read_physical_names() {
    const std::uint64_t n = in_.count("the physical name count");
    for (std::uint64_t i = 0; i < n; ++i) {
      const long long dim = in_.integer("a physical dimension");
      const long long tag = in_.integer("a physical tag");
      std::string name(in_.require("a quoted physical name"));
      while (name.size() < 2 || name.front() != '"' || name.back() != '"') {
        if (name.empty() || name.front() != '"') in_.fail("expected a quoted physical name");
        name += ' ';
        name += in_.require("the end of a quoted physical name");
      }
      name = name.substr(1, name.size() - 2);
      const std::string prefix = dim == 3 ? "region_" : dim == 2 ? "boundary_" : "";
      if (prefix.empty() || name.compare(0, prefix.size(), prefix) != 0) continue;
      std::int64_t value = 0;
      const std::string digits = name.substr(prefix.size());
      std::size_t used = 0;
      try {
        value = std::stoll(digits, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != digits.size() || value < INT32_MIN || value > INT32_MAX) continue;
      named_[{static_cast<int>(dim), tag}] = static_cast<int>(value);
    }
  }

  void read_entities() {
    std::uint64_t n[4];
    for (auto& c : n) c = in_.count("an entity count");
    for (int dim = 0; dim < 4; ++dim) {
      for (std::uint64_t i = 0; i < n[dim]; ++i) {
        const long long tag = in_.integer("an entity tag");
        in_.skip_reals(dim == 0 ? 3 : 6);
        const std::uint64_t np = in_.count("the physical tag count");
        for (std::uint64_t k = 0; k < np; ++k) {
          const long long phys = in_.integer("a physical tag");
          if (k == 0) entity_physical_[{dim, tag}] = phys;
        }
        if (dim > 0) in_.skip_reals(in_.count("the bounding entity count"));
      }
    }
  }

  /// The tag an element of entity (dim, tag) carries: the value of its region_N / boundary_N
  /// group, else its physical tag, else the entity tag.
  int tag_of(int dim, long long entity, long long physical, bool have_physical) {
    if (!have_physical) {
      auto it = entity_physical_.find({dim, entity});
      if (it != entity_physical_.end()) physical = it->second, have_physical = true;
    }
    if (have_physical) {
      auto named = named_.find({dim, physical});
      if (named != named_.end()) return named->second;
    }
    const long long v = have_physical ? physical : entity;
    if (v < INT32_MIN || v > INT32_MAX)
      in_.fail("tag " + std::to_string(v) + " does not fit an int");
    return static_cast<int>(v);
  }

  void add_node(long long tag) {
    if (!node_index_.emplace(tag, static_cast<VertexId>(node_index_.size())).second)
      in_.fail("node tag " + std::to_string(tag) + " appears twice");
    if (node_index_.size() >= kNone) in_.fail("too many nodes");
  }

  void read_nodes41() {
    const std::uint64_t blocks = in_.count("the node block count");
    const std::uint64_t total = in_.count("the node count");
    in_.count("the smallest node tag");
    in_.count("the largest node tag");
    mesh_.coords.reserve(3 * in_.reserve_hint(total));
    for (std::uint64_t b = 0; b < blocks; ++b) {
      const std::uint64_t dim = in_.count("the block's entity dimension");
      if (dim > 3) in_.fail("expected an entity dimension 0..3, got " + std::to_string(dim));
      in_.integer("the block's entity tag");
      const std::uint64_t parametric = in_.count("the parametric flag");
      const std::uint64_t n = in_.count("the block's node count");
      for (std::uint64_t i = 0; i < n; ++i) add_node(in_.integer("a node tag"));
      for (std::uint64_t i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k) mesh_.coords.push_back(in_.coordinate());
        // Parametric nodes add one coordinate per dimension of their entity (u; u v; u v w).
        if (parametric) in_.skip_reals(dim);
      }
    }
    if (node_index_.size() != total)
      in_.fail("the header announces " + std::to_string(total) + " nodes, the blocks hold " +
               std::to_string(node_index_.size()));
  }

  void read_nodes22() {
    const std::uint64_t n = in_.count("the node count");
    mesh_.coords.reserve(3 * in_.reserve_hint(n));
    for (std::uint64_t i = 0; i < n; ++i) {
      add_node(in_.integer("a node tag"));
      for (int k = 0; k < 3; ++k) mesh_.coords.push_back(in_.coordinate());
    }
  }

  VertexId node(long long tag) {
    auto it = node_index_.find(tag);
    if (it == node_index_.end())
      in_.fail("element refers to node " + std::to_string(tag) + ", which is not in $Nodes");
    return it->second;
  }

  /// One element of `type` whose node tags come next; `tag` is its region or marker.
  void read_element(long long type, int tag) {
    const int dim = dim_of_type(type), nodes = nodes_of_type(type);
    if (nodes == 0) in_.fail("unknown element type " + std::to_string(type));
    if (dim == 3 && type != 4 && type != 11)
      in_.fail("element type " + std::to_string(type) +
               " is not a tetrahedron (only types 4 and 11 are read)");
    VertexId v[4] = {0, 0, 0, 0};
    for (int k = 0; k < nodes; ++k) {
      const VertexId id = node(in_.integer("a node tag"));
      if (k < 4) v[k] = id;
    }
    if (dim == 3) {
      mesh_.tet_vertices.insert(mesh_.tet_vertices.end(), v, v + 4);
      mesh_.tet_region.push_back(tag);
    } else if (dim == 2 && (type == 2 || type == 9)) {
      faces_.tri.insert(faces_.tri.end(), v, v + 3);
      faces_.marker.push_back(tag);
    }
  }

  void read_elements41() {
    const std::uint64_t blocks = in_.count("the element block count");
    in_.count("the element count");
    in_.count("the smallest element tag");
    in_.count("the largest element tag");
    for (std::uint64_t b = 0; b < blocks; ++b) {
      const std::uint64_t dim = in_.count("the block's entity dimension");
      const long long entity = in_.integer("the block's entity tag");
      const long long type = in_.integer("the block's element type");
      const std::uint64_t n = in_.count("the block's element count");
      if (dim > 3 || (nodes_of_type(type) != 0 && dim_of_type(type) != static_cast<int>(dim)))
        in_.fail("element type " + std::to_string(type) + " in a block of dimension " +
                 std::to_string(dim));
      const int tag = dim >= 2 ? tag_of(static_cast<int>(dim), entity, 0, false) : 0;
      for (std::uint64_t i = 0; i < n; ++i) {
        in_.integer("an element tag");
        read_element(type, tag);
      }
    }
  }

  void read_elements22() {
    const std::uint64_t n = in_.count("the element count");
    for (std::uint64_t i = 0; i < n; ++i) {
      in_.integer("an element tag");
      const long long type = in_.integer("an element type");
      const std::uint64_t ntags = in_.count("the tag count");
      long long physical = 0, entity = 0;
      for (std::uint64_t k = 0; k < ntags; ++k) {
        const long long t = in_.integer("an element tag value");
        if (k == 0) physical = t;
        if (k == 1) entity = t;
      }
      const int dim = dim_of_type(type);
      // 2.2 has no $Entities: physical tag 0 means "none", and the entity tag stands in.
      const int tag = dim >= 2 ? tag_of(dim, entity, physical, ntags > 0 && physical != 0) : 0;
      read_element(type, tag);
    }
  }

  std::string path_;
  detail::TokenStream in_;
  int version_ = 41;
  TetMesh mesh_;
  BoundaryFaces faces_;
  std::unordered_map<long long, VertexId> node_index_;
  std::map<std::pair<int, long long>, long long> entity_physical_;
  std::map<std::pair<int, long long>, int> named_;
};

}  // namespace

TetMesh read_msh(const std::string& path, BoundaryFaces* faces) {
  const std::string text = detail::load_file(path);
  MshReader reader(path, text);
  return reader.read(faces);
}

}  // namespace delmesh::io
