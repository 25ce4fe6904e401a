/// \file
/// The `delmesh._delmesh` extension: generate() and the readers, writers and checks around it
/// for Python (docs/python.md). The pure-Python package `delmesh` (python/delmesh/__init__.py)
/// re-exports it and adds the meshio and PyVista conversions.
///
/// Ownership: a Python Mesh owns its C++ Mesh; every array it hands out is a read-only numpy
/// view with the Mesh as base object, so the arrays are never copied and stay valid as long as
/// any view is alive. Inputs are copied once into a Plc (convert.hpp).
///
/// Threads: the GIL is released while a mesh is generated, written or read. The progress
/// callback reacquires it to check for signals (Ctrl-C raises KeyboardInterrupt through
/// PyErr_CheckSignals) and to call the user's callback; a Python exception there stops the
/// run (the library throws CancelledError, nothing is written) and is re-raised as it was.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "apps/cli/mosfet.hpp"
#include "convert.hpp"
#include "delmesh/delmesh.hpp"

namespace delmesh::python {

namespace {

// --- errors ---------------------------------------------------------------------------------

/// The Python exception types, one per ErrorKind, all derived from delmesh.Error.
struct ErrorTypes {
  PyObject* base = nullptr;
  PyObject* by_kind[9] = {};
};
ErrorTypes& error_types() {
  static ErrorTypes types;
  return types;
}

PyObject* new_error_type(py::module_& m, const char* name, PyObject* bases, const char* doc) {
  const std::string qualified = std::string("delmesh.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));
  return type;
}

void define_errors(py::module_& m) {
  ErrorTypes& t = error_types();
  t.base = new_error_type(m, "Error", PyExc_Exception,
                          "Every error delmesh raises. Attributes: kind (str: 'read', 'write', "
                          "'invalid input', 'invalid argument', 'degenerate input', 'surface', "
                          "'empty', 'cancelled', 'internal') and report (the input check's "
                          "problems, a list of dicts, or None).");
  auto both = [&](PyObject* other) {
    return py::make_tuple(py::handle(t.base), py::handle(other));
  };
  py::tuple input_bases = both(PyExc_ValueError);
  py::tuple argument_bases = both(PyExc_ValueError);
  py::tuple read_bases = both(PyExc_OSError);
  py::tuple write_bases = both(PyExc_OSError);
  auto at = [&](ErrorKind k) -> PyObject*& { return t.by_kind[static_cast<int>(k)]; };
  at(ErrorKind::Read) = new_error_type(m, "ReadError", read_bases.ptr(),
                                       "A file could not be opened or does not follow its format.");
  at(ErrorKind::Write) =
      new_error_type(m, "WriteError", write_bases.ptr(),
                     "A file could not be written (the destination is left as it was).");
  at(ErrorKind::InvalidInput) = new_error_type(
      m, "InputError", input_bases.ptr(),
      "The input is unusable (open or crossing surfaces, non-planar facets, coordinates out of "
      "range). `report` lists the problems with facet and vertex indices.");
  at(ErrorKind::InvalidArgument) = new_error_type(m, "ArgumentError", argument_bases.ptr(),
                                                  "An option out of its documented range.");
  at(ErrorKind::Degenerate) = new_error_type(m, "DegenerateError", t.base,
                                             "The input is degenerate (all points coplanar, ...).");
  at(ErrorKind::Surface) =
      new_error_type(m, "SurfaceError", t.base, "The conforming surface could not be built.");
  at(ErrorKind::Empty) = new_error_type(
      m, "EmptyError", t.base, "Nothing to mesh: every part of space is outside or a hole.");
  at(ErrorKind::Cancelled) =
      new_error_type(m, "CancelledError", t.base, "The progress callback returned False.");
  at(ErrorKind::Internal) =
      new_error_type(m, "InternalError", t.base, "A failure valid input should not cause (a bug).");
}

py::object report_list(const PlcCheckReport& report) {
  py::list problems;
  for (const PlcProblem& p : report.problems) {
    py::list facets, vertices;
    for (std::uint32_t f : p.facets)
      if (f != kNone) facets.append(f);
    for (std::uint32_t v : p.vertices)
      if (v != kNone) vertices.append(v);
    py::dict d;
    d["kind"] = to_string(p.kind);
    d["error"] = is_error(p.kind);
    d["facets"] = facets;
    d["vertices"] = vertices;
    d["value"] = p.value;
    d["message"] = p.message;
    problems.append(d);
  }
  return problems;
}

/// The message of `delmesh mesh` for the same failure: the source (a file name, when the Plc
/// came from one), the library's message and, for invalid input, the check's summary.
std::string cli_message(const Error& e, const std::string& source) {
  std::string message = source.empty() ? e.what() : source + ": " + e.what();
  if (e.kind() == ErrorKind::InvalidInput) {
    if (const PlcCheckReport* report = e.input_report()) {
      const std::string summary = report->summary();
      if (!summary.empty() && message.find(summary) == std::string::npos)
        message.append("\n").append(summary);
    }
  }
  while (!message.empty() && message.back() == '\n') message.pop_back();
  return message;
}

/// Raises the Python exception of `e` (the error indicator is set; the caller throws
/// error_already_set or returns).
void set_error(const Error& e, const std::string& source) {
  const ErrorTypes& t = error_types();
  PyObject* type = t.by_kind[static_cast<int>(e.kind())];
  if (!type) type = t.base;
  py::object instance = py::reinterpret_borrow<py::object>(type)(cli_message(e, source));
  instance.attr("kind") = to_string(e.kind());
  instance.attr("report") = e.input_report() ? report_list(*e.input_report()) : py::none();
  PyErr_SetObject(type, instance.ptr());
}

/// A delmesh::Error raised from a call with a known source, translated with it.
[[noreturn]] void raise(const Error& e, const std::string& source) {
  set_error(e, source);
  throw py::error_already_set();
}

// --- progress and cancellation --------------------------------------------------------------

/// The progress callback of one run: signals first, then the user's callback. A Python
/// exception is kept (type, value, traceback) and restored when the library has unwound.
class ProgressBridge {
 public:
  explicit ProgressBridge(py::object callback) : callback_(std::move(callback)) {}
  ~ProgressBridge() {
    Py_XDECREF(type_);
    Py_XDECREF(value_);
    Py_XDECREF(traceback_);
  }
  ProgressBridge(const ProgressBridge&) = delete;
  ProgressBridge& operator=(const ProgressBridge&) = delete;

  /// Called with the GIL released.
  bool operator()(const Progress& p) {
    py::gil_scoped_acquire gil;
    if (failed_) return false;
    if (PyErr_CheckSignals() != 0) return keep_error();
    if (!callback_.is_none()) {
      PyObject* r =
          PyObject_CallFunction(callback_.ptr(), "snn", p.stage, static_cast<Py_ssize_t>(p.done),
                                static_cast<Py_ssize_t>(p.total));
      if (!r) return keep_error();
      const bool stop = r == Py_False;
      Py_DECREF(r);
      if (stop) return false;
    }
    return true;
  }

  /// After the library threw CancelledError: re-raise the kept Python exception, if any.
  void rethrow_kept() {
    if (!failed_) return;
    PyErr_Restore(type_, value_, traceback_);
    type_ = value_ = traceback_ = nullptr;
    failed_ = false;
    throw py::error_already_set();
  }

 private:
  bool keep_error() {
    PyErr_Fetch(&type_, &value_, &traceback_);
    failed_ = true;
    return false;
  }

  py::object callback_;
  bool failed_ = false;
  PyObject *type_ = nullptr, *value_ = nullptr, *traceback_ = nullptr;
};

// --- the input ------------------------------------------------------------------------------

/// A Plc with the file it came from (for messages).
struct PyPlc {
  Plc plc;
  std::string source;
};

void add_optional(Plc& plc, py::handle regions, py::handle holes, py::handle extra_points) {
  if (!regions.is_none()) add_regions(plc, regions);
  if (!holes.is_none()) {
    std::vector<double> h = to_points(holes, "holes", true);
    plc.holes.insert(plc.holes.end(), h.begin(), h.end());
  }
  if (!extra_points.is_none()) {
    std::vector<double> e = to_points(extra_points, "extra_points", true);
    plc.extra_points.insert(plc.extra_points.end(), e.begin(), e.end());
  }
}

PyPlc make_plc(py::handle points, py::handle faces, py::handle face_markers, py::handle regions,
               py::handle holes, py::handle extra_points) {
  PyPlc p;
  p.plc.points = to_points(points, "points");
  if (!faces.is_none()) {
    add_faces(p.plc, faces, face_markers);
  } else if (!face_markers.is_none()) {
    throw py::value_error("face_markers without faces");
  }
  add_optional(p.plc, regions, holes, extra_points);
  return p;
}

std::string fspath(py::handle path) {
  return py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
}

py::object json_loads(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

py::list region_list(const std::vector<RegionSummary>& regions) {
  py::list out;
  for (const RegionSummary& r : regions) {
    py::dict d;
    d["id"] = r.id;
    d["attribute"] = r.attribute;
    d["tets"] = r.tets;
    d["volume"] = r.volume;
    d["max_volume"] = r.max_volume > 0 ? py::object(py::float_(r.max_volume)) : py::none();
    out.append(d);
  }
  return out;
}

py::dict check_dict(const CheckResult& c) {
  py::dict d;
  d["valid"] = c.ok();
  d["errors"] = c.errors;
  d["truncated"] = c.truncated;
  return d;
}

// --- the result -----------------------------------------------------------------------------

/// A generated Mesh with the source of its input (for messages).
struct PyMesh {
  Mesh mesh;
  std::string source;
};

const PyMesh& mesh_of(py::handle self) {
  return self.cast<const PyMesh&>();
}

// --- the calls --------------------------------------------------------------------------------

FillMethod fill_method(const std::string& fill) {
  if (fill == "insert") return FillMethod::Insert;
  if (fill == "front") return FillMethod::Front;
  throw py::value_error("fill must be 'insert' or 'front', got '" + fill + "'");
}

double optional_double(py::handle v, const char* name, double none_value) {
  if (v.is_none()) return none_value;
  const double d = v.cast<double>();
  if (std::isnan(d)) throw py::value_error(std::string(name) + " is NaN");
  return d;
}

PyMesh tetrahedralize(py::handle points, py::handle faces, py::handle face_markers,
                      py::handle regions, py::handle holes, py::handle radius_edge,
                      py::handle max_volume, py::handle sizes, double min_dihedral, bool delaunay,
                      double feature_angle, py::handle extra_points, const std::string& fill,
                      py::handle progress, py::handle improve_time, double sliver_angle,
                      std::size_t max_steiner, bool check_input, bool check) {
  // The input: arrays, or a Plc (to which regions, holes and extra points are added).
  PyPlc local;
  const PyPlc* input = &local;
  if (py::isinstance<PyPlc>(points)) {
    if (!faces.is_none() || !face_markers.is_none())
      throw py::value_error("faces and face_markers go with points; a Plc has its own facets");
    const PyPlc& given = points.cast<const PyPlc&>();
    if (regions.is_none() && holes.is_none() && extra_points.is_none()) {
      input = &given;
    } else {
      local = given;
      add_optional(local.plc, regions, holes, extra_points);
    }
  } else {
    if (faces.is_none()) throw py::value_error("faces are required with points (or pass a Plc)");
    local = make_plc(points, faces, face_markers, regions, holes, extra_points);
  }

  GenerateOptions options;
  options.radius_edge = optional_double(radius_edge, "radius_edge", 0);
  options.max_volume = optional_double(max_volume, "max_volume", -1);
  if (!sizes.is_none()) {
    if (PyNumber_Check(sizes.ptr()) && !py::isinstance<py::array>(sizes)) {
      options.size = optional_double(sizes, "sizes", 0);
    } else {
      options.sizes = to_doubles(sizes, "sizes", input->plc.num_points());
    }
  }
  options.min_dihedral = min_dihedral;
  options.delaunay = delaunay;
  options.feature_angle = feature_angle;
  options.fill = fill_method(fill);
  options.improve_time = optional_double(improve_time, "improve_time", -1);
  options.sliver_angle = sliver_angle;
  options.max_steiner_points = max_steiner;
  options.input_check.check_intersections = check_input;
  options.check = check;

  ProgressBridge bridge(py::reinterpret_borrow<py::object>(progress));
  options.progress = [&bridge](const Progress& p) { return bridge(p); };
  PyMesh out;
  out.source = input->source;
  try {
    py::gil_scoped_release nogil;
    out.mesh = generate(input->plc, options);
  } catch (const CancelledError& e) {
    bridge.rethrow_kept();
    raise(e, input->source);
  } catch (const Error& e) {
    raise(e, input->source);
  }
  return out;
}

/// The real tets of a TetMesh (neither ghosts nor deleted slots), 4 ids each.
std::vector<VertexId> real_tets(const TetMesh& mesh) {
  std::vector<VertexId> tets;
  tets.reserve(mesh.tet_vertices.size());
  for (TetId t = 0; t < mesh.num_tet_slots(); ++t) {
    if (mesh.is_deleted(t) || mesh.is_ghost(t)) continue;
    for (int i = 0; i < 4; ++i) tets.push_back(mesh.vertex(t, i));
  }
  return tets;
}

/// A TetMesh without adjacency from (N, 3) points and (K, 4) tets, for the quality report.
TetMesh tet_mesh_from_arrays(py::handle points, py::handle tets, py::handle regions) {
  TetMesh mesh;
  mesh.coords = to_points(points, "points");
  py::array a = py::module_::import("numpy").attr("asarray")(tets);
  if (!(a.size() == 0 && a.ndim() <= 2) && (a.ndim() != 2 || a.shape(1) != 4))
    throw py::value_error("tets must be a (K, 4) integer array, got shape " + shape_string(a));
  const std::size_t k = a.size() == 0 ? 0 : static_cast<std::size_t>(a.shape(0));
  if (k) {
    const char kind = a.dtype().kind();
    if (kind != 'i' && kind != 'u')
      throw py::value_error("tets must hold integers, got dtype " +
                            py::str(a.dtype()).cast<std::string>());
    py::array_t<std::int64_t, py::array::c_style | py::array::forcecast> ids(a);
    const std::size_t n = mesh.num_vertices();
    mesh.tet_vertices.resize(4 * k);
    for (std::size_t i = 0; i < 4 * k; ++i) {
      const std::int64_t v = ids.data()[i];
      if (v < 0 || static_cast<std::uint64_t>(v) >= n) {
        throw py::value_error("tets: tet " + std::to_string(i / 4) + " refers to vertex " +
                              std::to_string(v) + ", but there are " + std::to_string(n) +
                              " points");
      }
      mesh.tet_vertices[i] = static_cast<VertexId>(v);
    }
  }
  mesh.tet_adjacent.assign(4 * k, kNone);
  mesh.tet_flags.assign(k, 0);
  mesh.vertex_tet.assign(mesh.num_vertices(), kNone);
  if (!regions.is_none()) {
    const std::vector<int> r = to_ints(regions, "regions", k);
    mesh.tet_region.assign(r.begin(), r.end());
  }
  return mesh;
}

}  // namespace

}  // namespace delmesh::python

PYBIND11_MODULE(_delmesh, module) {
  using namespace delmesh;
  using namespace delmesh::python;
  module.doc() =
      "delmesh: quality tetrahedral meshes of piecewise linear complexes (docs/python.md).";
  module.attr("__version__") = DELMESH_VERSION;
  define_errors(module);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      set_error(e, "");
    }
  });

  // --- Plc -----------------------------------------------------------------------------------
  py::class_<PyPlc>(module, "Plc", R"doc(
A boundary description (a piecewise linear complex, TetGen's .poly model): points, facets made
of polygons (with hole points inside a facet), facet markers, volume holes, region seeds and
extra points. Build one in code or read one with delmesh.read(path); mesh it with
delmesh.tetrahedralize(plc, ...).

    plc = delmesh.Plc(points)                  # (N, 3)
    plc.add_facet([0, 1, 2, 3], marker=1)      # one polygon
    plc.add_facet([[4, 5, 6, 7], [8, 9, 10, 11]], marker=2, holes=[[0.5, 0.5, 1.0]])
    plc.add_region((0.5, 0.5, 0.5), id=1, max_volume=0.01)
    plc.add_hole((2.0, 0.5, 0.5))

Array properties are copies (a Plc can still grow).)doc")
      .def(py::init([](py::handle points, py::handle faces, py::handle face_markers,
                       py::handle regions, py::handle holes, py::handle extra_points) {
             if (points.is_none()) {
               if (!faces.is_none()) throw py::value_error("faces without points");
               PyPlc p;
               add_optional(p.plc, regions, holes, extra_points);
               return p;
             }
             return make_plc(points, faces, face_markers, regions, holes, extra_points);
           }),
           py::arg("points") = py::none(), py::arg("faces") = py::none(), py::kw_only(),
           py::arg("face_markers") = py::none(), py::arg("regions") = py::none(),
           py::arg("holes") = py::none(), py::arg("extra_points") = py::none(),
           "Plc(points=None, faces=None, *, face_markers=None, regions=None, holes=None, "
           "extra_points=None): the arguments of tetrahedralize().")
      .def(
          "add_points",
          [](PyPlc& self, py::handle points) {
            const std::size_t first = self.plc.num_points();
            std::vector<double> xyz = to_points(points, "points", true);
            self.plc.points.insert(self.plc.points.end(), xyz.begin(), xyz.end());
            return first;
          },
          py::arg("points"), "Appends (N, 3) points; returns the index of the first.")
      .def(
          "add_faces",
          [](PyPlc& self, py::handle faces, py::handle markers) {
            const std::size_t first = self.plc.num_facets();
            add_faces(self.plc, faces, markers);
            return first;
          },
          py::arg("faces"), py::kw_only(), py::arg("markers") = py::none(),
          "Appends one facet per face ((M, k) integer array or a list of polygons), with "
          "markers (M integers, default 0); returns the index of the first.")
      .def(
          "add_facet",
          [](PyPlc& self, py::handle polygons, int marker, py::handle holes) {
            return add_facet(self.plc, polygons, marker, holes);
          },
          py::arg("polygons"), py::kw_only(), py::arg("marker") = 0, py::arg("holes") = py::none(),
          "Appends one facet: a polygon (a sequence of vertex indices) or a list of polygons in "
          "one plane (outer and inner loops; 2 vertices: a segment, 1: a point inside the "
          "facet). `holes`: points in the facet's plane inside the parts that are not part of "
          "the facet. Returns the facet's index.")
      .def(
          "add_region",
          [](PyPlc& self, py::handle point, int id, py::handle max_volume) {
            std::vector<double> p = to_points(point, "point", true);
            if (p.size() != 3) throw py::value_error("point must be one (x, y, z)");
            PlcRegion r;
            for (int i = 0; i < 3; ++i) r.point[i] = p[static_cast<std::size_t>(i)];
            r.id = id;
            r.attribute = id;
            r.max_volume = optional_double(max_volume, "max_volume", -1);
            self.plc.regions.push_back(r);
          },
          py::arg("point"), py::arg("id"), py::arg("max_volume") = py::none(),
          "Adds a region seed: the part of space around `point` bounded by facets is region "
          "`id`, refined to tets of at most `max_volume` when given.")
      .def(
          "add_hole",
          [](PyPlc& self, py::handle point) {
            std::vector<double> p = to_points(point, "point", true);
            self.plc.holes.insert(self.plc.holes.end(), p.begin(), p.end());
          },
          py::arg("point"),
          "Adds volume hole points: the parts of space around them are not meshed.")
      .def(
          "add_extra_points",
          [](PyPlc& self, py::handle points) {
            std::vector<double> p = to_points(points, "points", true);
            self.plc.extra_points.insert(self.plc.extra_points.end(), p.begin(), p.end());
          },
          py::arg("points"), "Adds points the mesh must contain (TetGen's -i).")
      .def_property_readonly("num_points", [](const PyPlc& p) { return p.plc.num_points(); })
      .def_property_readonly("num_facets", [](const PyPlc& p) { return p.plc.num_facets(); })
      .def_property_readonly(
          "points", [](const PyPlc& p) { return adopt(std::vector<double>(p.plc.points), 3); },
          "(N, 3) float64, a copy.")
      .def_property_readonly(
          "facet_markers",
          [](const PyPlc& p) { return adopt(std::vector<int>(p.plc.facet_markers), 1); },
          "(F,) int32, a copy.")
      .def_property_readonly(
          "holes", [](const PyPlc& p) { return adopt(std::vector<double>(p.plc.holes), 3); },
          "(H, 3) float64: volume hole points, a copy.")
      .def_property_readonly(
          "extra_points",
          [](const PyPlc& p) { return adopt(std::vector<double>(p.plc.extra_points), 3); },
          "(E, 3) float64, a copy.")
      .def_property_readonly(
          "regions",
          [](const PyPlc& p) {
            py::list out;
            for (const PlcRegion& r : p.plc.regions) {
              out.append(py::make_tuple(
                  r.point[0], r.point[1], r.point[2], r.id,
                  r.max_volume > 0 ? py::object(py::float_(r.max_volume)) : py::none()));
            }
            return out;
          },
          "Region seeds as (x, y, z, id, max_volume or None).")
      .def(
          "facet",
          [](const PyPlc& p, std::size_t f) {
            if (f >= p.plc.num_facets()) throw py::index_error("facet index out of range");
            py::list loops;
            for (std::size_t q = p.plc.facet_first_polygon(f);
                 q < p.plc.facet_first_polygon(f) + p.plc.facet_num_polygons(f); ++q) {
              std::span<const std::uint32_t> loop = p.plc.polygon(q);
              loops.append(
                  py::list(py::cast(std::vector<std::uint32_t>(loop.begin(), loop.end()))));
            }
            return loops;
          },
          py::arg("index"), "The polygons of facet `index`, as lists of vertex indices.")
      .def_readonly("source", &PyPlc::source, "The file read, or '' for a Plc built in code.")
      .def("__repr__", [](const PyPlc& p) {
        return "<delmesh.Plc: " + std::to_string(p.plc.num_points()) + " points, " +
               std::to_string(p.plc.num_facets()) + " facets, " +
               std::to_string(p.plc.regions.size()) + " regions, " +
               std::to_string(p.plc.num_holes()) + " holes" +
               (p.source.empty() ? std::string() : ", from " + p.source) + ">";
      });

  // --- Mesh ------------------------------------------------------------------------------------
  py::class_<PyMesh>(module, "Mesh", R"doc(
A tetrahedral mesh made by delmesh.tetrahedralize(). Its arrays are read-only numpy views of
the mesh's own memory (no copies); they stay valid as long as they are referenced.

    points          (N, 3) float64   input points first (in input order), then Steiner points
    tets            (K, 4) uint32    positively oriented
    tet_regions     (K,)   int32     region id per tet
    boundary_faces  (F, 3) uint32    triangles on input facets (boundary and interfaces)
    face_markers    (F,)   int32     the facet marker of each
    input_vertex    (P,)   uint32    the vertex of each input point (0xFFFFFFFF: unused)

Vertex ids are uint32 (the library's own type); np.asarray(m.tets, dtype=np.int64) gives
signed ids where a library needs them (to_meshio() does that).)doc")
      .def_property_readonly(
          "points",
          [](py::object self) {
            const Mesh& m = mesh_of(self).mesh;
            return view(m.points().data(), m.num_vertices(), 3, self);
          },
          "(N, 3) float64, read-only view.")
      .def_property_readonly(
          "tets",
          [](py::object self) {
            const Mesh& m = mesh_of(self).mesh;
            return view(m.tets().data(), m.num_tets(), 4, self);
          },
          "(K, 4) uint32 vertex ids, positively oriented, read-only view.")
      .def_property_readonly(
          "tet_regions",
          [](py::object self) {
            const Mesh& m = mesh_of(self).mesh;
            return view(m.tet_regions().data(), m.tet_regions().size(), 1, self);
          },
          "(K,) int32 region ids, read-only view.")
      .def_property_readonly(
          "boundary_faces",
          [](py::object self) {
            const Mesh& m = mesh_of(self).mesh;
            return view(m.boundary_faces().data(), m.num_boundary_faces(), 3, self);
          },
          "(F, 3) uint32: every triangle on an input facet, once, oriented outwards "
          "(interfaces: from the lower region into the higher), read-only view.")
      .def_property_readonly(
          "face_markers",
          [](py::object self) {
            const Mesh& m = mesh_of(self).mesh;
            return view(m.face_markers().data(), m.face_markers().size(), 1, self);
          },
          "(F,) int32 facet markers, read-only view.")
      .def_property_readonly(
          "input_vertex",
          [](py::object self) {
            const Mesh& m = mesh_of(self).mesh;
            return view(m.input_vertex().data(), m.input_vertex().size(), 1, self);
          },
          "(P,) uint32: the mesh vertex of each input point (0xFFFFFFFF for an unused one).")
      .def_property_readonly("num_points", [](const PyMesh& p) { return p.mesh.num_vertices(); })
      .def_property_readonly("num_tets", [](const PyMesh& p) { return p.mesh.num_tets(); })
      .def_property_readonly(
          "regions", [](const PyMesh& p) { return region_list(p.mesh.regions()); },
          "One dict per region, sorted by id: id, attribute, tets, volume, max_volume.")
      .def_property_readonly(
          "stats", [](const PyMesh& p) { return json_loads(report_json(p.mesh)); },
          "The report of `delmesh mesh --json` as a dict: input and stage counts, refinement "
          "and improvement statistics, regions, quality, seconds per stage, warnings.")
      .def(
          "quality",
          [](const PyMesh& p) { return json_loads(quality_report_json(p.mesh.quality())); },
          "The quality report (dihedral angles, radius-edge ratios, volumes, histograms) as a "
          "dict, the `quality` member of stats.")
      .def(
          "check",
          [](const PyMesh& p) {
            CheckResult c;
            {
              py::gil_scoped_release nogil;
              c = p.mesh.check();
            }
            return check_dict(c);
          },
          "The conformity check against the input (topology, orientation, facet coverage, "
          "markers, region volumes; the Delaunay test while the mesh is Delaunay): a dict with "
          "valid (bool), errors (list of str) and truncated.")
      .def(
          "write",
          [](const PyMesh& p, py::handle path) {
            const std::string file = fspath(path);
            std::vector<std::string> written;
            try {
              py::gil_scoped_release nogil;
              written = p.mesh.write(file);
            } catch (const Error& e) {
              raise(e, "");
            }
            return written;
          },
          py::arg("path"),
          "Writes the mesh; the format from the extension: .vtu (with the boundary triangles), "
          ".msh (Gmsh 4.1), .mesh (Medit), .node/.ele/.face (all three). Atomic: on an error "
          "the destination is left as it was. Returns the files written.")
      .def("__repr__", [](const PyMesh& p) {
        return "<delmesh.Mesh: " + std::to_string(p.mesh.num_vertices()) + " points, " +
               std::to_string(p.mesh.num_tets()) + " tets, " +
               std::to_string(p.mesh.num_boundary_faces()) + " boundary faces, " +
               std::to_string(p.mesh.regions().size()) + " regions>";
      });

  // --- functions -------------------------------------------------------------------------------
  module.def("tetrahedralize", &tetrahedralize, py::arg("points"), py::arg("faces") = py::none(),
             py::kw_only(), py::arg("face_markers") = py::none(), py::arg("regions") = py::none(),
             py::arg("holes") = py::none(), py::arg("radius_edge") = py::none(),
             py::arg("max_volume") = py::none(), py::arg("sizes") = py::none(),
             py::arg("min_dihedral") = 15.0, py::arg("delaunay") = false,
             py::arg("feature_angle") = 0.0, py::arg("extra_points") = py::none(),
             py::arg("fill") = "insert", py::arg("progress") = py::none(),
             py::arg("improve_time") = py::none(), py::arg("sliver_angle") = 0.0,
             py::arg("max_steiner") = 0, py::arg("check_input") = true, py::arg("check") = false,
             R"doc(
Mesh a closed surface or a Plc into quality tetrahedra (the `delmesh mesh` command).

points        (N, 3) coordinates (any float or int dtype, any memory order), or a delmesh.Plc
faces         (M, k) integer array (triangles, quads, ...: one facet per row) or a list of
              polygons of any lengths; None with a Plc. Facets with inner loops or hole
              points: build a Plc (Plc.add_facet).
face_markers  (M,) integers, one per face, kept on the boundary faces they become (default 0)
regions       list of (x, y, z, id) or (x, y, z, id, max_volume): region seeds; every tet gets
              the id of the region it lies in (0 without seeds)
holes         (H, 3) points inside volume holes (not meshed)
radius_edge   radius-edge ratio bound (-q, TetGen's -q); at least 1.1; None: no bound
max_volume    largest tet volume everywhere (--max-volume, TetGen's -a); None: no bound
sizes         target edge length: one number everywhere, or (N,) per input point (TetGen's
              .mtr; entries <= 0: none there)
min_dihedral  target smallest dihedral angle of the improvement after refinement, degrees
              (--min-dihedral, (0, 70.5])
delaunay      refine but keep the Delaunay property: no improvement (--delaunay)
feature_angle facets within this many degrees of flat form one patch (--feature-angle)
extra_points  (E, 3) points the mesh must contain (TetGen's -i)
fill          'insert' (Bowyer-Watson) or 'front' (advancing front): the same tets
progress      callable(stage, done, total), called at the start of every stage ('check',
              'surface', 'classify', 'fill', 'refine', 'improve', 'quality', 'verify') and
              now and then inside long ones; return False to cancel (delmesh.CancelledError),
              or raise: the exception propagates (Ctrl-C raises KeyboardInterrupt the same way)
improve_time  wall-clock budget of the improvement, seconds (--improve-time); None: none
sliver_angle  sliver-aware refinement, degrees (--sliver-angle); 0: off
max_steiner   limit on the conforming surface's Steiner points (--max-steiner); 0: automatic
check_input   test the input for crossing facets (--no-check-input turns it off)
check         run the conformity check after meshing (--check); result in stats['valid']

Without a bound (radius_edge, max_volume, sizes) the mesh has the surface's points only and
is Delaunay. Refinement starts when any bound is set. The GIL is released while meshing.

Returns a delmesh.Mesh. Raises ValueError for arrays of the wrong shape or dtype, NaN or
out-of-range indices; delmesh.InputError (with .report) for a defective surface;
delmesh.ArgumentError for an option out of range; other delmesh.Error subclasses for the
remaining failures (docs/python.md).)doc");

  module.def(
      "read",
      [](py::handle path) {
        PyPlc p;
        p.source = fspath(path);
        try {
          py::gil_scoped_release nogil;
          p.plc = io::read_plc(p.source);
        } catch (const Error& e) {
          raise(e, "");
        }
        return p;
      },
      py::arg("path"),
      "Reads a boundary description: .poly .smesh .off .stl .ply .obj .mesh (every input "
      "format of `delmesh mesh`). Returns a delmesh.Plc. Raises delmesh.ReadError naming the "
      "file and line.");

  module.def(
      "read_extra_points",
      [](PyPlc& plc, py::handle path) {
        const std::string file = fspath(path);
        try {
          io::read_extra_points(file, plc.plc);
        } catch (const Error& e) {
          raise(e, "");
        }
      },
      py::arg("plc"), py::arg("path"),
      "Adds the points of a TetGen .node file to plc's extra points (`delmesh mesh --extra`).");

  module.def(
      "read_sizes",
      [](py::handle path) {
        std::vector<double> sizes;
        try {
          sizes = io::read_sizes(fspath(path));
        } catch (const Error& e) {
          raise(e, "");
        }
        return adopt(std::move(sizes), 1);
      },
      py::arg("path"), "Reads a TetGen .mtr file: one target edge length per input point.");

  module.def(
      "delaunay",
      [](py::handle points) {
        std::vector<double> xyz = to_points(points, "points");
        std::vector<VertexId> tets;
        try {
          py::gil_scoped_release nogil;
          DelaunayResult r = delmesh::delaunay(xyz);
          tets = real_tets(r.mesh);
        } catch (const Error& e) {
          raise(e, "");
        }
        return adopt(std::move(tets), 4);
      },
      py::arg("points"),
      "The Delaunay tetrahedralization of (N, 3) points (`delmesh delaunay`): a (K, 4) uint32 "
      "array of point indices, positively oriented. Exact predicates with symbolic "
      "perturbation: the result is unique. Duplicate points are in no tet. Raises "
      "delmesh.DegenerateError when the points span no volume.");

  module.def(
      "quality",
      [](py::handle points, py::handle tets, py::handle regions) {
        const TetMesh mesh = tet_mesh_from_arrays(points, tets, regions);
        QualityReport report;
        try {
          py::gil_scoped_release nogil;
          report = quality_report(mesh);
        } catch (const Error& e) {
          raise(e, "");
        }
        return json_loads(quality_report_json(report));
      },
      py::arg("points"), py::arg("tets"), py::kw_only(), py::arg("regions") = py::none(),
      "The quality report of any tet mesh (`delmesh quality`): (N, 3) points, (K, 4) tets and "
      "optionally (K,) region ids. A dict: counts, volumes, edge lengths, dihedral angles, "
      "radius-edge and radius ratios, the low tail of the smallest dihedral angle, histograms "
      "and per-region figures.");

  module.def(
      "demo_plc",
      [] {
        PyPlc p;
        p.plc = cli::mosfet_plc();
        p.source = "demo";
        return p;
      },
      "The MOS transistor of `delmesh demo`: 32 points, 29 facets, 5 regions (substrate 1, "
      "source 2, drain 3, oxide 4, gate 5), contacts as facet markers (source 1, drain 2, gate "
      "3, bulk 4).");
}
