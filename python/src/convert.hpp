#pragma once
/// \file
/// numpy and Python sequences to the library's flat arrays and back, for the `delmesh` module.
///
/// Inputs are accepted in any numeric dtype and memory order (float32, int32, Fortran order,
/// strided views): each is converted once into the library's own storage (a Plc's vectors), so
/// nothing points into the caller's buffer after the call returns. Every rule an input breaks is
/// a ValueError (a TypeError for a non-numeric object) naming the argument, the expected shape
/// and what was found.
///
/// Outputs are views: a numpy array over memory a Python object owns (a Mesh) with that object
/// as its base, read-only, so the memory lives as long as any view does and is never copied.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "delmesh/surface/plc.hpp"

namespace delmesh::python {

namespace py = pybind11;

/// An (N, 3) array of finite coordinates (N may be 0), as 3N doubles, row major. A 1D array of
/// three numbers is one point when `allow_single` is set.
std::vector<double> to_points(py::handle obj, const char* name, bool allow_single = false);

/// A 1D array of n numbers (float64).
std::vector<double> to_doubles(py::handle obj, const char* name, std::size_t n);

/// A 1D array of n integers that fit an int.
std::vector<int> to_ints(py::handle obj, const char* name, std::size_t n);

/// Appends the faces to `plc`, one facet each: an (M, k) integer array (k >= 3: triangles,
/// quads, ...) or a sequence of polygons of any lengths. Indices in [0, num_points). `markers`
/// (None or M integers) become the facet markers, 0 otherwise.
void add_faces(Plc& plc, py::handle faces, py::handle markers);

/// Appends one facet made of `polygons`: one index sequence (a single polygon) or a sequence
/// of them (an outer loop and inner loops, segments, isolated points), with hole points in the
/// facet's plane.
std::size_t add_facet(Plc& plc, py::handle polygons, int marker, py::handle holes);

/// Appends region seeds: a sequence of (x, y, z, id) or (x, y, z, id, max_volume).
void add_regions(Plc& plc, py::handle regions);

/// A read-only view of `rows` by `cols` elements at `data`, owned by `base`.
template <typename T>
py::array view(const T* data, std::size_t rows, std::size_t cols, py::handle base) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(rows)};
  std::vector<py::ssize_t> strides{static_cast<py::ssize_t>(cols * sizeof(T))};
  if (cols != 1) {
    shape.push_back(static_cast<py::ssize_t>(cols));
    strides.push_back(sizeof(T));
  }
  static const T empty{};
  py::array a(py::dtype::of<T>(), shape, strides, data ? data : &empty, base);
  a.attr("flags").attr("writeable") = false;
  return a;
}

/// A numpy array taking over `values` (no copy), `rows` by `cols` (cols 1: 1D).
template <typename T>
py::array adopt(std::vector<T>&& values, std::size_t cols) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  const std::size_t rows = cols ? owned->size() / cols : 0;
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(rows)};
  std::vector<py::ssize_t> strides{static_cast<py::ssize_t>(cols * sizeof(T))};
  if (cols != 1) {
    shape.push_back(static_cast<py::ssize_t>(cols));
    strides.push_back(sizeof(T));
  }
  static const T empty{};
  return py::array(py::dtype::of<T>(), shape, strides, owned->empty() ? &empty : owned->data(),
                   owner);
}

/// "(3, 4)" for an array's shape.
std::string shape_string(const py::array& a);

}  // namespace delmesh::python
