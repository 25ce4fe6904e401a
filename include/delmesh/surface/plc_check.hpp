#pragma once
/// \file
/// Checks that a Plc is a valid boundary description before it is meshed (DESIGN.md §7), and
/// the exact-duplicate vertex merge.
///
/// `check_plc` lists every problem it finds, each naming the facets, vertices and coordinates
/// involved, so a user can find the defect in the input file:
///
/// | kind               | severity | meaning                                                     |
/// |--------------------|----------|-------------------------------------------------------------|
/// | InvalidInput       | error    | array shapes, a vertex index out of range, a non-finite
/// coordinate (nothing else is checked then) | | DuplicateVertex    | warning  | two points with
/// exactly equal coordinates (merged by merge_duplicate_vertices) | | DegenerateFacet    | error |
/// a polygon of >= 3 entries with fewer than 3 distinct vertices, or all vertices on one line (zero
/// area); a facet without any such polygon | | DuplicateFacet     | warning  | a facet of one
/// polygon with the same vertex set as an earlier one (an interface listed by both of its regions);
/// left out of the intersection test; remove_duplicate_facets drops it | | NonPlanarFacet     |
/// error    | a vertex farther from the facet's plane than planarity_tolerance x facet diameter |
/// | InvalidFacet       | error    | the facet cannot be triangulated in its plane: its loops cross
/// each other, or its holes remove all of it | | OpenEdge           | error    | a polygon edge
/// used by exactly one facet (a hole in the boundary) | | NonManifoldEdge    | warning  | an edge
/// used by more than two facets of which two leave it on the same side (coplanar, folded onto each
/// other there), so they cannot bound regions consistently; an edge in more than two facets that
/// each leave it in their own direction is a triple line (the interfaces of several regions,
/// internal facets, solids sharing an edge): counted in PlcCheckReport::triple_lines, not a problem
/// | | InconsistentOrientation | warning | two single-polygon facets sharing an edge (used by just
/// these two) both run along it in the same direction: one of them is flipped (harmless for
/// meshing, fatal for inside/outside by orientation) | | NonManifoldVertex  | warning  | the facets
/// around a vertex form several fans joined only at it (two solids touching at a point) | |
/// IntersectingFacets | error    | two facets that meet other than along shared edges and vertices
/// |
///
/// All decisions except planarity are exact: duplicates compare coordinates with ==, zero area
/// and facet intersection use the exact predicates of geom/predicates.hpp. Vertices are compared
/// after merging exact duplicates, so two facets that share a point through two coincident copies
/// count as sharing it.
///
/// Facet intersection: every facet that is not a triangle is triangulated in its own plane
/// (surface/facet_triangulation.hpp: constrained Delaunay, holes removed), and every
/// pair of triangles of different facets whose bounding boxes overlap (found with an AABB tree)
/// is tested exactly (Devillers & Guigue 2002 give the case analysis: separation by the planes,
/// then edge/triangle tests). Pairs sharing one vertex may touch only at it, pairs sharing an
/// edge only along it (coplanar pairs folded onto each other overlap).

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "delmesh/error.hpp"
#include "delmesh/mesh/tet_mesh.hpp"
#include "delmesh/surface/plc.hpp"

namespace delmesh {

enum class PlcProblemKind : std::uint8_t {
  InvalidInput,
  DuplicateVertex,
  DegenerateFacet,
  DuplicateFacet,
  NonPlanarFacet,
  InvalidFacet,
  OpenEdge,
  NonManifoldEdge,
  InconsistentOrientation,
  NonManifoldVertex,
  IntersectingFacets,
};
inline constexpr std::size_t kNumPlcProblemKinds = 11;

/// "duplicate vertex", "open edge", ...
const char* to_string(PlcProblemKind kind);
/// True for the kinds the mesher cannot proceed with (see the table above).
bool is_error(PlcProblemKind kind);

struct PlcProblem {
  PlcProblemKind kind = PlcProblemKind::InvalidInput;
  /// Facets involved (IntersectingFacets, InconsistentOrientation: both; DuplicateFacet: the
  /// first copy and the repeat; DegenerateFacet/NonPlanarFacet: facets[0];
  /// OpenEdge: the one facet; NonManifoldEdge: the first one), else kNone.
  std::array<std::uint32_t, 2> facets{kNone, kNone};
  /// Vertices involved (edges: both ends; DuplicateVertex: the kept copy and the duplicate;
  /// NonPlanarFacet: the farthest vertex; NonManifoldVertex: the vertex), indices of the
  /// input Plc (for merged copies, the first one), else kNone.
  std::array<std::uint32_t, 2> vertices{kNone, kNone};
  /// NonPlanarFacet: distance / facet diameter; NonManifoldEdge: number of facets;
  /// NonManifoldVertex: number of fans; else 0.
  double value = 0;
  /// One line for a person: what, where (indices and coordinates).
  std::string message;
};

struct PlcCheckOptions {
  /// NonPlanarFacet when a vertex's distance from the facet's plane (through the centroid of
  /// its vertices, normal by Newell's method) exceeds this times the facet's diameter. 1e-6
  /// accepts polygons written with single-precision coordinates; TetGen's -T default is 1e-8.
  double planarity_tolerance = 1e-6;
  /// Report OpenEdge problems (turn off for open surfaces meant as internal constraints).
  bool require_closed = true;
  /// Run the facet intersection test (the most expensive check).
  bool check_intersections = true;
  /// At most this many problems of each kind are listed; the rest are only counted.
  std::size_t max_listed_per_kind = 50;
};

struct PlcCheckReport {
  std::vector<PlcProblem> problems;  ///< listed problems, grouped by kind in enum order
  std::array<std::size_t, kNumPlcProblemKinds> counts{};  ///< all problems found, per kind
  std::size_t num_triangles_tested = 0;                   ///< triangles the intersection test used
  std::size_t num_pairs_tested = 0;                       ///< triangle pairs tested exactly
  /// Edges used by more than two facets that bound regions consistently (each facet leaves
  /// the edge in its own direction): where three or more regions, or internal facets, meet.
  /// The normal case of a multi-region input, so counted rather than reported.
  std::size_t triple_lines = 0;

  std::size_t count(PlcProblemKind k) const { return counts[static_cast<std::size_t>(k)]; }
  bool has_errors() const;
  /// Total number of errors (warnings excluded).
  std::size_t num_errors() const;
  /// A multi-line text: one summary line per kind found, then the listed errors.
  std::string summary() const;
};

/// Runs every check. Never throws for a defective input (it reports it).
PlcCheckReport check_plc(const Plc& plc, const PlcCheckOptions& options = {});

/// Thrown by require_valid_plc when the report has errors.
class PlcError : public Error {
 public:
  explicit PlcError(PlcCheckReport report);
  const PlcCheckReport& report() const { return report_; }
  const PlcCheckReport* input_report() const noexcept override { return &report_; }

 private:
  PlcCheckReport report_;
};

/// check_plc, throwing PlcError when there is any error; returns the report (warnings only).
PlcCheckReport require_valid_plc(const Plc& plc, const PlcCheckOptions& options = {});

struct MergedPlc {
  Plc plc;  ///< input with every exact duplicate replaced by its first copy
  /// #P of the input: new index of each input point. Kept points keep their relative order.
  std::vector<std::uint32_t> old_to_new;
  std::size_t num_merged = 0;  ///< input points dropped
};

/// Merges points with exactly equal coordinates (the first copy is kept, with its marker and
/// attributes) and renumbers facets and segments. Polygons keep their length: a polygon that had
/// two copies of one point now repeats a vertex, which check_plc reports as degenerate when it
/// leaves fewer than three distinct vertices.
MergedPlc merge_duplicate_vertices(const Plc& plc);

/// `plc` without the facets that repeat an earlier facet (single polygon, same vertex set after
/// merging exact duplicate vertices, any order or orientation). `kept`, when given, receives
/// the input index of every facet kept, in order.
Plc remove_duplicate_facets(const Plc& plc, std::vector<std::uint32_t>* kept = nullptr);

}  // namespace delmesh
