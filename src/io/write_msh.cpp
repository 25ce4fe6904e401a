/// Gmsh MSH 4.1 ASCII writer (Gmsh reference manual, "MSH file format", version 4.1): sections
/// $MeshFormat, $PhysicalNames, $Entities, $Nodes, $Elements.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "delmesh/io/error.hpp"
#include "delmesh/io/mesh_writers.hpp"
#include "io/atomic_file.hpp"
#include "io/boundary_util.hpp"

namespace delmesh::io {

namespace {

/// One geometric entity (a volume per region, a surface per marker) with its elements.
struct Entity {
  int value = 0;                      ///< region or marker
  int physical = 0;                   ///< physical tag
  std::vector<std::size_t> elements;  ///< tet slots (volumes) or face indices (surfaces)
  std::array<double, 6> box{
      std::numeric_limits<double>::infinity(),  std::numeric_limits<double>::infinity(),
      std::numeric_limits<double>::infinity(),  -std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  void grow(const double* p) {
    for (int k = 0; k < 3; ++k) {
      box[k] = std::min(box[k], p[k]);
      box[3 + k] = std::max(box[3 + k], p[k]);
    }
  }
};

/// Entities for the sorted distinct values of a map value → elements; physical tags are the
/// values when all are positive, else 1, 2, ...
std::vector<Entity> make_entities(std::map<int, std::vector<std::size_t>>& groups) {
  std::vector<Entity> entities;
  bool all_positive = true;
  for (const auto& [value, elements] : groups) all_positive = all_positive && value > 0;
  for (auto& [value, elements] : groups) {
    Entity e;
    e.value = value;
    e.physical = all_positive ? value : static_cast<int>(entities.size() + 1);
    e.elements = std::move(elements);
    entities.push_back(std::move(e));
  }
  return entities;
}

void append_box(std::string& b, const Entity& e) {
  for (int k = 0; k < 6; ++k) {
    b += ' ';
    // An entity without elements (only possible for the default volume of an empty mesh).
    detail::append_double(b, std::isfinite(e.box[k]) ? e.box[k] : 0.0);
  }
}

}  // namespace

void write_msh(const TetMesh& mesh, const std::string& path, const BoundaryFaces* given) {
  BoundaryFaces storage;
  const BoundaryFaces& faces = detail::resolve_faces(mesh, given, storage, path);
  const std::size_t nv = mesh.num_vertices();

  std::map<int, std::vector<std::size_t>> region_tets;
  for (TetId t = 0; t < mesh.num_tet_slots(); ++t) {
    if (detail::is_output_tet(mesh, t)) {
      region_tets[detail::checked_tet_region(mesh, t, path)].push_back(t);
    }
  }
  if (region_tets.empty()) region_tets[1];  // the node block needs an entity
  std::map<int, std::vector<std::size_t>> marker_faces;
  for (std::size_t i = 0; i < faces.size(); ++i) marker_faces[faces.marker[i]].push_back(i);

  std::vector<Entity> volumes = make_entities(region_tets);
  std::vector<Entity> surfaces = make_entities(marker_faces);
  for (Entity& e : volumes) {
    for (std::size_t t : e.elements) {
      for (int i = 0; i < 4; ++i) e.grow(mesh.point(mesh.vertex(TetId(t), i)));
    }
  }
  for (Entity& e : surfaces) {
    for (std::size_t f : e.elements) {
      for (int i = 0; i < 3; ++i) e.grow(mesh.point(faces.tri[3 * f + i]));
    }
  }

  detail::AtomicFile file(path);
  std::string& b = file.buffer();
  b += "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";

  b += "$PhysicalNames\n";
  detail::append_uint(b, volumes.size() + surfaces.size());
  b += '\n';
  for (const Entity& e : surfaces) {
    b += "2 ";
    detail::append_int(b, e.physical);
    b += " \"boundary_";
    detail::append_int(b, e.value);
    b += "\"\n";
  }
  for (const Entity& e : volumes) {
    b += "3 ";
    detail::append_int(b, e.physical);
    b += " \"region_";
    detail::append_int(b, e.value);
    b += "\"\n";
  }
  b += "$EndPhysicalNames\n";

  // Surfaces and volumes list no bounding entities: the mesh is not tied to a CAD model.
  b += "$Entities\n0 0 ";
  detail::append_uint(b, surfaces.size());
  b += ' ';
  detail::append_uint(b, volumes.size());
  b += '\n';
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    detail::append_uint(b, i + 1);
    append_box(b, surfaces[i]);
    b += " 1 ";
    detail::append_int(b, surfaces[i].physical);
    b += " 0\n";
  }
  for (std::size_t i = 0; i < volumes.size(); ++i) {
    detail::append_uint(b, i + 1);
    append_box(b, volumes[i]);
    b += " 1 ";
    detail::append_int(b, volumes[i].physical);
    b += " 0\n";
  }
  b += "$EndEntities\n";

  // All vertices in one block on volume 1: node tag = vertex id + 1.
  b += "$Nodes\n";
  if (nv == 0) {
    b += "0 0 0 0\n";
  } else {
    b += "1 ";
    detail::append_uint(b, nv);
    b += " 1 ";
    detail::append_uint(b, nv);
    b += "\n3 1 0 ";
    detail::append_uint(b, nv);
    b += '\n';
    for (std::size_t v = 0; v < nv; ++v) {
      detail::append_uint(b, v + 1);
      b += '\n';
      file.maybe_flush();
    }
    for (std::size_t v = 0; v < nv; ++v) {
      for (int k = 0; k < 3; ++k) {
        if (k > 0) b += ' ';
        detail::append_double(b, mesh.coords[3 * v + k]);
      }
      b += '\n';
      file.maybe_flush();
    }
  }
  b += "$EndNodes\n";

  std::size_t num_tets = 0;
  std::size_t blocks = 0;
  for (const Entity& e : volumes) {
    num_tets += e.elements.size();
    blocks += !e.elements.empty();
  }
  blocks += surfaces.size();
  const std::size_t num_elements = faces.size() + num_tets;
  b += "$Elements\n";
  detail::append_uint(b, blocks);
  b += ' ';
  detail::append_uint(b, num_elements);
  b += num_elements == 0 ? " 0 0\n" : " 1 ";
  if (num_elements > 0) {
    detail::append_uint(b, num_elements);
    b += '\n';
  }
  std::size_t tag = 0;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    b += "2 ";
    detail::append_uint(b, i + 1);
    b += " 2 ";
    detail::append_uint(b, surfaces[i].elements.size());
    b += '\n';
    for (std::size_t f : surfaces[i].elements) {
      detail::append_uint(b, ++tag);
      for (int k = 0; k < 3; ++k) {
        b += ' ';
        detail::append_uint(b, std::uint64_t(faces.tri[3 * f + k]) + 1);
      }
      b += '\n';
      file.maybe_flush();
    }
  }
  for (std::size_t i = 0; i < volumes.size(); ++i) {
    if (volumes[i].elements.empty()) continue;
    b += "3 ";
    detail::append_uint(b, i + 1);
    b += " 4 ";
    detail::append_uint(b, volumes[i].elements.size());
    b += '\n';
    for (std::size_t t : volumes[i].elements) {
      detail::append_uint(b, ++tag);
      for (int k = 0; k < 4; ++k) {
        b += ' ';
        detail::append_uint(b, std::uint64_t(mesh.vertex(TetId(t), k)) + 1);
      }
      b += '\n';
      file.maybe_flush();
    }
  }
  b += "$EndElements\n";
  file.commit();
}

}  // namespace delmesh::io
