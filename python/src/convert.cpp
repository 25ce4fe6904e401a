#include "convert.hpp"

#include <cmath>
#include <limits>
#include <span>

namespace delmesh::python {

namespace {

/// The object as a numpy array (np.asarray semantics: an array is taken as it is, a sequence is
/// converted). Ragged sequences and non-numeric objects are refused.
py::array as_array(py::handle obj, const char* name) {
  if (py::isinstance<py::array>(obj)) return py::reinterpret_borrow<py::array>(obj);
  py::array a;
  try {
    a = py::module_::import("numpy").attr("asarray")(obj);
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_ValueError) && !e.matches(PyExc_TypeError)) throw;
    throw py::value_error(std::string(name) + " must be an array of numbers: " + e.what());
  }
  return a;
}

char kind_of(const py::array& a) {
  return a.dtype().kind();
}

bool is_integer_kind(char k) {
  return k == 'i' || k == 'u';
}

bool is_number_kind(char k) {
  return k == 'i' || k == 'u' || k == 'f';
}

void require_number_kind(const py::array& a, const char* name) {
  if (!is_number_kind(kind_of(a))) {
    throw py::value_error(std::string(name) + " must hold numbers, got dtype " +
                          py::str(a.dtype()).cast<std::string>());
  }
}

void require_integer_kind(const py::array& a, const char* name) {
  if (!is_integer_kind(kind_of(a))) {
    throw py::value_error(std::string(name) + " must hold integers, got dtype " +
                          py::str(a.dtype()).cast<std::string>());
  }
}

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IndexArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

/// Vertex indices of a polygon or a face array, checked against the points.
void require_indices(std::span<const std::int64_t> ids, std::size_t num_points, const char* name,
                     std::size_t first_item, std::size_t per_item) {
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const std::int64_t v = ids[k];
    if (v < 0 || static_cast<std::uint64_t>(v) >= num_points) {
      const std::size_t item = first_item + (per_item ? k / per_item : 0);
      throw py::value_error(std::string(name) + ": face " + std::to_string(item) +
                            " refers to vertex " + std::to_string(v) + ", but there are " +
                            std::to_string(num_points) + " points");
    }
  }
}

/// One polygon: a 1D sequence of vertex indices, copied as 32-bit ids.
std::vector<std::uint32_t> to_polygon(py::handle obj, std::size_t num_points, const char* name,
                                      std::size_t item) {
  py::array a = as_array(obj, name);
  if (a.ndim() != 1) {
    throw py::value_error(std::string(name) + ": face " + std::to_string(item) +
                          " must be a sequence of vertex indices, got shape " + shape_string(a));
  }
  if (a.size() > 0) require_integer_kind(a, name);
  IndexArray ids(a);
  std::span<const std::int64_t> s(ids.data(), static_cast<std::size_t>(ids.size()));
  require_indices(s, num_points, name, item, 0);
  return {s.begin(), s.end()};
}

bool is_sequence(py::handle obj) {
  return !py::isinstance<py::str>(obj) && !py::isinstance<py::bytes>(obj) &&
         PySequence_Check(obj.ptr());
}

int to_int(py::handle obj, const char* what) {
  if (py::isinstance<py::bool_>(obj) || !PyIndex_Check(obj.ptr())) {
    // Accept integral floats (3.0), as numpy rows of a float regions array give them.
    if (py::isinstance<py::float_>(obj) ||
        py::isinstance(obj, py::module_::import("numpy").attr("floating"))) {
      const double d = obj.cast<double>();
      if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) <= std::numeric_limits<int>::max())
        return static_cast<int>(d);
    }
    throw py::value_error(std::string(what) + " must be an integer, got " +
                          py::repr(obj).cast<std::string>());
  }
  const long long v = obj.cast<long long>();
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw py::value_error(std::string(what) +
                          " does not fit a 32-bit integer: " + std::to_string(v));
  return static_cast<int>(v);
}

double to_double(py::handle obj, const std::string& what) {
  if (py::isinstance<py::bool_>(obj) || !PyNumber_Check(obj.ptr()))
    throw py::value_error(what + ": expected a number, got " + py::repr(obj).cast<std::string>());
  return py::float_(py::reinterpret_borrow<py::object>(obj)).cast<double>();
}

}  // namespace

std::string shape_string(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (i) s += ", ";
    s += std::to_string(a.shape(i));
  }
  if (a.ndim() == 1) s += ",";
  return s + ")";
}

std::vector<double> to_points(py::handle obj, const char* name, bool allow_single) {
  py::array a = as_array(obj, name);
  if (a.size() == 0 && a.ndim() <= 2 && (a.ndim() < 2 || a.shape(1) == 3 || a.shape(0) == 0))
    return {};
  const bool single = allow_single && a.ndim() == 1 && a.shape(0) == 3;
  if (!single && (a.ndim() != 2 || a.shape(1) != 3)) {
    throw py::value_error(std::string(name) +
                          " must be an (N, 3) array of coordinates, got shape " + shape_string(a));
  }
  require_number_kind(a, name);
  DoubleArray c(a);
  std::vector<double> xyz(c.data(), c.data() + c.size());
  for (std::size_t k = 0; k < xyz.size(); ++k) {
    if (!std::isfinite(xyz[k])) {
      throw py::value_error(std::string(name) + ": point " + std::to_string(k / 3) +
                            " has a non-finite coordinate (" + std::to_string(xyz[k]) + ")");
    }
  }
  return xyz;
}

std::vector<double> to_doubles(py::handle obj, const char* name, std::size_t n) {
  py::array a = as_array(obj, name);
  if (a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n) {
    throw py::value_error(std::string(name) + " must be a 1D array of " + std::to_string(n) +
                          " numbers, got shape " + shape_string(a));
  }
  if (n == 0) return {};
  require_number_kind(a, name);
  DoubleArray c(a);
  std::vector<double> v(c.data(), c.data() + c.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (std::isnan(v[k]))
      throw py::value_error(std::string(name) + "[" + std::to_string(k) + "] is NaN");
  }
  return v;
}

std::vector<int> to_ints(py::handle obj, const char* name, std::size_t n) {
  py::array a = as_array(obj, name);
  if (a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n) {
    throw py::value_error(std::string(name) + " must be a 1D array of " + std::to_string(n) +
                          " integers, got shape " + shape_string(a));
  }
  if (n == 0) return {};
  require_integer_kind(a, name);
  IndexArray c(a);
  std::vector<int> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::int64_t x = c.data()[k];
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max()) {
      throw py::value_error(std::string(name) + "[" + std::to_string(k) +
                            "] does not fit a 32-bit integer: " + std::to_string(x));
    }
    v[k] = static_cast<int>(x);
  }
  return v;
}

void add_faces(Plc& plc, py::handle faces, py::handle markers) {
  const std::size_t first_facet = plc.num_facets();
  const std::size_t num_points = plc.num_points();
  // An array, or a sequence of equal-length rows, is one face per row; any other sequence is a
  // list of polygons of their own lengths.
  bool rows = py::isinstance<py::array>(faces);
  std::size_t count = 0;
  if (!rows) {
    if (!is_sequence(faces)) {
      throw py::type_error("faces must be an (M, k) integer array or a sequence of polygons, got " +
                           py::repr(faces).cast<std::string>());
    }
    py::sequence seq = py::reinterpret_borrow<py::sequence>(faces);
    count = seq.size();
    rows = true;
    py::ssize_t width = -1;
    for (py::handle item : seq) {
      if (!is_sequence(item)) {
        rows = false;
        break;
      }
      const py::ssize_t n = py::len(item);
      if (width >= 0 && n != width) {
        rows = false;
        break;
      }
      width = n;
    }
  }
  if (rows) {
    py::array a = as_array(faces, "faces");
    if (a.size() == 0 && a.ndim() <= 2) {
      count = 0;
    } else {
      if (a.ndim() != 2 || a.shape(1) < 3) {
        throw py::value_error(
            "faces must be an (M, k) integer array with k >= 3 (or a list of "
            "polygons), got shape " +
            shape_string(a));
      }
      require_integer_kind(a, "faces");
      IndexArray ids(a);
      const std::size_t m = static_cast<std::size_t>(a.shape(0));
      const std::size_t k = static_cast<std::size_t>(a.shape(1));
      std::span<const std::int64_t> s(ids.data(), m * k);
      require_indices(s, num_points, "faces", 0, k);
      plc.polygon_vertices.reserve(plc.polygon_vertices.size() + m * k);
      plc.polygon_offsets.reserve(plc.polygon_offsets.size() + m);
      plc.facet_polygon_offsets.reserve(plc.facet_polygon_offsets.size() + m);
      plc.facet_hole_offsets.reserve(plc.facet_hole_offsets.size() + m);
      plc.facet_markers.reserve(plc.facet_markers.size() + m);
      std::vector<std::uint32_t> loop(k);
      for (std::size_t f = 0; f < m; ++f) {
        for (std::size_t j = 0; j < k; ++j) loop[j] = static_cast<std::uint32_t>(s[f * k + j]);
        plc.add_facet(loop, 0);
      }
      count = m;
    }
  } else {
    py::sequence seq = py::reinterpret_borrow<py::sequence>(faces);
    for (std::size_t f = 0; f < count; ++f) {
      std::vector<std::uint32_t> loop = to_polygon(seq[f], num_points, "faces", f);
      if (loop.size() < 3) {
        throw py::value_error("faces: face " + std::to_string(f) + " has " +
                              std::to_string(loop.size()) +
                              " vertices; a face needs at least 3 (use Plc.add_facet for "
                              "segments and points inside a facet)");
      }
      plc.add_facet(loop, 0);
    }
  }
  if (!markers.is_none()) {
    std::vector<int> m = to_ints(markers, "face_markers", count);
    std::copy(m.begin(), m.end(),
              plc.facet_markers.begin() + static_cast<std::ptrdiff_t>(first_facet));
  }
}

std::size_t add_facet(Plc& plc, py::handle polygons, int marker, py::handle holes) {
  if (!is_sequence(polygons) && !py::isinstance<py::array>(polygons))
    throw py::type_error("polygons must be a sequence of vertex indices or of polygons");
  py::sequence seq = py::reinterpret_borrow<py::sequence>(polygons);
  // A flat sequence of integers is one polygon.
  bool single = seq.size() > 0 && !is_sequence(seq[0]);
  if (py::isinstance<py::array>(polygons))
    single = py::reinterpret_borrow<py::array>(polygons).ndim() == 1;
  std::vector<std::vector<std::uint32_t>> loops;
  if (single) {
    loops.push_back(to_polygon(polygons, plc.num_points(), "polygons", 0));
  } else {
    for (std::size_t q = 0; q < seq.size(); ++q)
      loops.push_back(to_polygon(seq[q], plc.num_points(), "polygons", q));
  }
  if (loops.empty()) throw py::value_error("a facet needs at least one polygon");
  std::vector<double> hole_points;
  if (!holes.is_none()) hole_points = to_points(holes, "holes", true);
  const std::size_t f = plc.begin_facet(marker);
  for (const auto& loop : loops) {
    if (loop.empty()) throw py::value_error("polygons: an empty polygon");
    plc.add_polygon(loop);
  }
  for (std::size_t h = 0; h < hole_points.size(); h += 3)
    plc.add_facet_hole(hole_points[h], hole_points[h + 1], hole_points[h + 2]);
  return f;
}

void add_regions(Plc& plc, py::handle regions) {
  if (!is_sequence(regions) && !py::isinstance<py::array>(regions))
    throw py::type_error("regions must be a sequence of (x, y, z, id[, max_volume])");
  py::sequence seq = py::reinterpret_borrow<py::sequence>(regions);
  for (std::size_t r = 0; r < seq.size(); ++r) {
    py::handle item = seq[r];
    const std::string what = "regions[" + std::to_string(r) + "]";
    if (!is_sequence(item) && !py::isinstance<py::array>(item))
      throw py::value_error(what + " must be (x, y, z, id[, max_volume])");
    py::sequence t = py::reinterpret_borrow<py::sequence>(item);
    if (t.size() != 4 && t.size() != 5) {
      throw py::value_error(what + " must be (x, y, z, id[, max_volume]), got " +
                            std::to_string(t.size()) + " values");
    }
    PlcRegion region;
    for (int i = 0; i < 3; ++i) {
      region.point[i] = to_double(t[i], what);
      if (!std::isfinite(region.point[i]))
        throw py::value_error(what + ": the seed point is not finite");
    }
    region.id = to_int(t[3], (what + " id").c_str());
    region.attribute = region.id;
    if (t.size() == 5 && !t[4].is_none()) {
      region.max_volume = to_double(t[4], what);
      if (std::isnan(region.max_volume)) throw py::value_error(what + ": max_volume is NaN");
    }
    plc.regions.push_back(region);
  }
}

}  // namespace delmesh::python
