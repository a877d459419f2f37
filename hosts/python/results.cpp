// The Detection as Python objects (docs/python.md): every array a read-only numpy view of the
// Detection's own memory, which the view keeps alive; every nested object a reference into it.
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "bindings.h"
#include "primgrasp/output.h"
#include "primgrasp/io.h"
#include "primgrasp/types.h"

namespace primgrasp::python {
namespace {

template <typename T>
py::array view(const T* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides,
               const py::handle& owner) {
  py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::array view(const Eigen::Vector3d& v, const py::handle& owner) {
  return view(v.data(), {3}, {sizeof(double)}, owner);
}

py::array view(const Eigen::Matrix4d& m, const py::handle& owner) {  // column-major storage
  return view(m.data(), {4, 4}, {sizeof(double), 4 * sizeof(double)}, owner);
}

template <typename T>
py::array view(const std::vector<T>& v, const py::handle& owner) {
  return view(v.data(), {static_cast<py::ssize_t>(v.size())}, {sizeof(T)}, owner);
}

// A property giving a view of member `get(self)` of the bound object.
template <typename Self, typename Get>
auto viewed(Get get) {
  return [get](const py::object& self) { return view(get(self.cast<const Self&>()), self); };
}

// Each element of `items` as a reference that keeps `owner` alive.
template <typename T>
py::list referenced(const std::vector<T>& items, const py::handle& owner) {
  py::list out;
  for (const T& item : items) {
    out.append(py::cast(&item, py::return_value_policy::reference_internal, owner));
  }
  return out;
}

std::string detection_text(const Detection& d, bool indices, bool embed_config) {
  DetectionJsonOptions options;
  options.indices = indices;
  options.embed_config = embed_config;
  return detection_json_text(d, options);
}

py::object collision(const Grasp& g) {
  if (!g.collision.checked) return py::none();
  const GraspCollision& c = g.collision;
  py::dict d;
  d["free"] = c.free;
  d["support_plane"] = c.support_plane;
  d["own_object"] = c.own_object;
  d["objects"] = c.objects;
  d["unsegmented"] = c.unsegmented;
  d["travel"] = c.travel;
  return std::move(d);
}

void bind_grasp(py::module_& m) {
  py::class_<Grasp>(m, "Grasp")
      .def_property_readonly("kind", [](const Grasp& g) { return to_string(g.kind); })
      .def_readonly("label", &Grasp::label)
      .def_readonly("strategy", &Grasp::strategy)
      .def_property_readonly("g_p", viewed<Grasp>([](const Grasp& g) -> auto& { return g.g_p; }))
      .def_property_readonly("g_p_offset",
                             viewed<Grasp>([](const Grasp& g) -> auto& { return g.g_p_offset; }))
      .def_property_readonly("g1", viewed<Grasp>([](const Grasp& g) -> auto& { return g.g1; }))
      .def_property_readonly("g2", viewed<Grasp>([](const Grasp& g) -> auto& { return g.g2; }))
      .def_property_readonly("pose", viewed<Grasp>([](const Grasp& g) -> auto& { return g.pose; }))
      .def_property_readonly("pre_grasp",
                             viewed<Grasp>([](const Grasp& g) -> auto& { return g.pre_grasp; }))
      .def_readonly("object_width", &Grasp::object_width)
      .def_readonly("fits_gripper", &Grasp::fits_gripper)
      .def_readonly("score", &Grasp::score)
      .def_property_readonly("collision", &collision)
      .def("__repr__", [](const Grasp& g) {
        return "<primgrasp.Grasp " + std::string(to_string(g.kind)) + " '" + g.label + "'>";
      });
}

void bind_missing_grasp(py::module_& m) {
  py::class_<MissingGrasp>(m, "MissingGrasp")
      .def_readonly("label", &MissingGrasp::label)
      .def_property_readonly("reason", [](const MissingGrasp& g) { return to_string(g.reason); })
      .def_readonly("message", &MissingGrasp::message)
      .def_readonly("strategy", &MissingGrasp::strategy)
      .def("__repr__", [](const MissingGrasp& g) {
        return "<primgrasp.MissingGrasp '" + g.label + "': " + to_string(g.reason) + ">";
      });
}

void bind_primitive(py::module_& m) {
  py::class_<PrimitiveModel>(m, "Primitive")
      .def_readonly("type", &PrimitiveModel::type)
      .def_property_readonly(
          "params",
          [](const py::object& self) {
            py::dict d;
            for (const NamedParam& n : self.cast<const PrimitiveModel&>().params) {
              d[n.name.c_str()] = view(n.values, self);
            }
            return d;
          })
      .def_property_readonly("param_types",
                             [](const PrimitiveModel& p) {
                               py::dict d;
                               for (const NamedParam& n : p.params) {
                                 d[n.name.c_str()] = to_string(n.type);
                               }
                               return d;
                             })
      .def_readonly("rmse", &PrimitiveModel::rmse)
      .def_property_readonly("num_inliers",
                             [](const PrimitiveModel& p) { return p.inliers.size(); })
      .def("__repr__",
           [](const PrimitiveModel& p) { return "<primgrasp.Primitive " + p.type + ">"; });
}

void bind_object(py::module_& m) {
  using O = DetectedObject;
  py::class_<O>(m, "DetectedObject")
      .def_readonly("id", &O::id)
      .def_property_readonly("indices", viewed<O>([](const O& o) -> auto& { return o.indices; }))
      .def_readonly("num_points", &O::num_points)
      .def_property_readonly("centroid", viewed<O>([](const O& o) -> auto& { return o.centroid; }))
      .def_readonly("delta", &O::delta)
      .def_readonly("band", &O::band)
      .def_property_readonly("explained",
                             [](const O& o) {
                               py::dict d;
                               for (const auto& [name, fraction] : o.explained)
                                 d[name.c_str()] = fraction;
                               return d;
                             })
      .def_property_readonly("primitive",
                             [](const py::object& self) -> py::object {
                               const O& o = self.cast<const O&>();
                               if (!o.primitive) return py::none();
                               return py::cast(&*o.primitive,
                                               py::return_value_policy::reference_internal, self);
                             })
      .def_readonly("no_primitive_reason", &O::no_primitive_reason)
      .def_property_readonly(
          "grasps",
          [](const py::object& self) { return referenced(self.cast<const O&>().grasps, self); })
      .def_property_readonly("grasp_order",
                             viewed<O>([](const O& o) -> auto& { return o.grasp_order; }))
      .def_property_readonly("missing_grasps",
                             [](const py::object& self) {
                               return referenced(self.cast<const O&>().missing_grasps, self);
                             })
      .def("__repr__", [](const O& o) {
        return "<primgrasp.DetectedObject " + std::to_string(o.id) + ": " +
               (o.primitive ? o.primitive->type : "no primitive") + ", " +
               std::to_string(o.grasps.size()) + " grasps>";
      });
}

py::dict timing(const Detection& d) {
  py::dict t;
  for (const StageTiming& s : d.timing_ms) t[s.stage.c_str()] = s.ms;
  t["total"] = d.total_ms;
  return t;
}

void bind_detection(py::module_& m) {
  py::class_<InputInfo>(m, "Input")
      .def_readonly("path", &InputInfo::path)
      .def_readonly("points", &InputInfo::points)
      .def_readonly("organized", &InputInfo::organized)
      .def_readonly("width", &InputInfo::width)
      .def_readonly("height", &InputInfo::height);
  py::class_<SupportPlane>(m, "SupportPlane")
      .def_property_readonly(
          "normal", viewed<SupportPlane>([](const SupportPlane& p) -> auto& { return p.normal; }))
      .def_readonly("offset", &SupportPlane::offset)
      .def_property_readonly("inliers", viewed<SupportPlane>([](const SupportPlane& p) -> auto& {
                               return p.inliers;
                             }));
  py::class_<Detection, std::shared_ptr<Detection>>(m, "Detection")
      .def_property_readonly("input",
                             [](const py::object& self) {
                               return py::cast(&self.cast<const Detection&>().input,
                                               py::return_value_policy::reference_internal, self);
                             })
      .def_property_readonly("camera_to_base", viewed<Detection>([](const Detection& d) -> auto& {
                               return d.camera_to_base;
                             }))
      .def_readonly("frame_source", &Detection::frame_source)
      .def_property_readonly("support_plane",
                             [](const py::object& self) -> py::object {
                               const SupportPlane& p = self.cast<const Detection&>().support_plane;
                               if (!p.found) return py::none();
                               return py::cast(&p, py::return_value_policy::reference_internal,
                                               self);
                             })
      .def_property_readonly("objects",
                             [](const py::object& self) {
                               return referenced(self.cast<const Detection&>().objects, self);
                             })
      .def_property_readonly("timing_ms", &timing)
      .def_readonly("total_ms", &Detection::total_ms)
      .def("to_json", &detection_text, py::arg("indices") = false, py::arg("embed_config") = false)
      .def(
          "to_dict",
          [](const Detection& d, bool indices) {
            return py::module_::import("json").attr("loads")(detection_text(d, indices, false));
          },
          py::arg("indices") = false)
      .def(
          "save",
          [](const Detection& d, const py::handle& path, bool indices) {
            write_file_atomic(path_argument(path), detection_text(d, indices, false));
          },
          py::arg("path"), py::arg("indices") = false)
      .def("__repr__", [](const Detection& d) {
        return "<primgrasp.Detection of '" + d.input.path +
               "': " + std::to_string(d.objects.size()) + " objects>";
      });
}

}  // namespace

void bind_results(py::module_& m) {
  bind_grasp(m);
  bind_missing_grasp(m);
  bind_primitive(m);
  bind_object(m);
  bind_detection(m);
  m.def(
      "read_detection",
      [](const py::handle& path) {
        return std::make_shared<Detection>(read_detection(path_argument(path)));
      },
      py::arg("path"));
}

}  // namespace primgrasp::python
