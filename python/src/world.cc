// adcc.EditableScene (one robot, many worlds: editable_scene.h) and adcc.load_moveit (a MoveIt
// PlanningScene + MotionPlanRequest beside a URDF + SRDF: moveit_planning_scene.h).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>

#include "adcc/base/errors.h"
#include "adcc/geometry/shapes.h"
#include "adcc/scene/editable_scene.h"
#include "adcc/scene/moveit_planning_scene.h"
#include "adcc/scene/moveit_request.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "bindings.h"
#include "editable_scene_handle.h"
#include "scene_handle.h"

namespace adcc::python {
namespace {

// A pose from a 4x4 homogeneous matrix (numpy), or the identity.
Pose PoseOf(const std::optional<Eigen::Matrix4d>& T, const char* what) {
  if (!T) return Pose::Identity();
  if (!T->allFinite()) throw InputError("pose", what, "not finite");
  Pose X = Pose::Identity();
  X.matrix() = *T;
  const Mat3 R = X.linear();
  if ((R * R.transpose() - Mat3::Identity()).norm() > 1e-6 || R.determinant() < 0 || T->row(3) != Eigen::RowVector4d(0, 0, 0, 1))
    throw InputError("pose", what, "not a rigid transform (expected a 4x4 matrix [R t; 0 0 0 1], R a rotation)");
  return X;
}

std::shared_ptr<SceneHandle> Handle(std::shared_ptr<const CompiledScene> scene) {
  auto h = std::make_shared<SceneHandle>();
  h->scene = std::move(scene);
  h->Index();
  return h;
}

}  // namespace

std::shared_ptr<SceneHandle> PyEditableScene::Scene() {
  std::shared_ptr<const CompiledScene> s;
  {
    py::gil_scoped_release unlocked;
    s = editable->scene();
  }
  return Handle(std::move(s));
}

void PyEditableScene::Add(const std::string& name, TriangleMesh mesh, const std::optional<Eigen::Matrix4d>& pose) {
  editable->Add({.name = name, .mesh = std::move(mesh), .X_WO = PoseOf(pose, ("obstacle '" + name + "'").c_str())});
}

void PyEditableScene::AddShape(const std::string& name, const PrimitiveShape& shape,
                               const std::optional<Eigen::Matrix4d>& pose) {
  editable->Add({.name = name, .X_WO = PoseOf(pose, ("obstacle '" + name + "'").c_str()), .shapes = {shape}});
}

void BindWorld(py::module_& m) {
  py::class_<PyEditableScene>(m, "EditableScene", R"(A robot whose world is edited between checks.

    EditableScene(source, srdf="", models_dir=None, package_paths=[])

source is what Scene takes; its robot is compiled once (a Panda: about a second) and its fixed
obstacles become the first world. Obstacles are then added, moved and removed by name; scene()
compiles the robot into the current world (milliseconds) and returns a new adcc.Scene with a new
id, so a Checker's cache never answers for another world. Poses are 4x4 numpy matrices.)")
      .def(py::init([](const std::string& source, const std::string& srdf, const std::optional<std::string>& models_dir,
                       const std::vector<std::string>& package_paths) {
             auto p = std::make_unique<PyEditableScene>();
             const LoadOptions load = DefaultLoadOptions(models_dir, package_paths);
             py::gil_scoped_release unlocked;
             auto [robot, world] = SplitWorld(LoadSceneArgument(source, srdf, load));
             p->editable = std::make_unique<EditableScene>(std::make_shared<const CompiledScene>(CompileScene(robot)));
             p->editable->Replace(std::move(world));
             return p;
           }),
           py::arg("source"), py::arg("srdf") = "", py::arg("models_dir") = py::none(),
           py::arg("package_paths") = std::vector<std::string>{})
      .def("scene", &PyEditableScene::Scene, "The robot in the current world, an adcc.Scene.")
      .def("add_box", [](PyEditableScene& p, const std::string& name, const Vec3& size,
                         const std::optional<Eigen::Matrix4d>& pose) { p.AddShape(name, PrimitiveShape::Box(size), pose); },
           py::arg("name"), py::arg("size"), py::arg("pose") = py::none(),
           "A solid box of full side lengths size, kept exact (not tessellated).")
      .def("add_sphere", [](PyEditableScene& p, const std::string& name, double radius,
                            const std::optional<Eigen::Matrix4d>& pose) { p.AddShape(name, PrimitiveShape::Sphere(radius), pose); },
           py::arg("name"), py::arg("radius"), py::arg("pose") = py::none(), "A solid sphere, kept exact.")
      .def("add_cylinder",
           [](PyEditableScene& p, const std::string& name, double radius, double length,
              const std::optional<Eigen::Matrix4d>& pose) { p.AddShape(name, PrimitiveShape::Cylinder(radius, length), pose); },
           py::arg("name"), py::arg("radius"), py::arg("length"), py::arg("pose") = py::none(),
           "A solid cylinder along its z axis, centred at the pose, kept exact.")
      .def("add_capsule",
           [](PyEditableScene& p, const std::string& name, double radius, double length,
              const std::optional<Eigen::Matrix4d>& pose) { p.AddShape(name, PrimitiveShape::Capsule(radius, length), pose); },
           py::arg("name"), py::arg("radius"), py::arg("length"), py::arg("pose") = py::none(),
           "A capsule along its z axis (length between the centres of its end caps), kept exact.")
      .def("add_mesh",
           [](PyEditableScene& p, const std::string& name, const Eigen::Matrix<double, -1, 3, Eigen::RowMajor>& vertices,
              const Eigen::Matrix<int64_t, -1, 3, Eigen::RowMajor>& triangles, const std::optional<Eigen::Matrix4d>& pose) {
             TriangleMesh mesh;
             for (Eigen::Index i = 0; i < vertices.rows(); ++i) mesh.vertices.emplace_back(vertices.row(i).transpose());
             for (Eigen::Index i = 0; i < triangles.rows(); ++i) {
               std::array<uint32_t, 3> t{};
               for (int k = 0; k < 3; ++k) {
                 const int64_t v = triangles(i, k);
                 if (v < 0 || v >= vertices.rows())
                   throw InputError("add_mesh", "triangles[" + std::to_string(i) + "][" + std::to_string(k) + "]",
                                    "vertex index " + std::to_string(v) + " is not one of the " +
                                        std::to_string(vertices.rows()) + " vertices");
                 t[k] = uint32_t(v);
               }
               mesh.triangles.push_back(t);
             }
             p.Add(name, std::move(mesh), pose);
           },
           py::arg("name"), py::arg("vertices"), py::arg("triangles"), py::arg("pose") = py::none(),
           "A triangle mesh: (n, 3) vertices in the obstacle's frame, (m, 3) vertex indices.")
      .def("move", [](PyEditableScene& p, const std::string& name,
                      const Eigen::Matrix4d& pose) { p.editable->Move(name, PoseOf(pose, name.c_str())); },
           py::arg("name"), py::arg("pose"))
      .def("remove", [](PyEditableScene& p, const std::string& name) { p.editable->Remove(name); }, py::arg("name"))
      .def("disable", [](PyEditableScene& p, const std::string& a, const std::string& b) { p.editable->Disable(a, b); },
           py::arg("a"), py::arg("b"), "Never check this pair of objects (MoveIt's allowed collision).")
      .def("clear", [](PyEditableScene& p) { p.editable->Replace({}); }, "Removes every obstacle.")
      .def_property_readonly("obstacle_names", [](const PyEditableScene& p) {
        std::vector<std::string> names;
        for (const auto& o : p.editable->world().obstacles) names.push_back(o.name);
        return names;
      });

  m.def(
      "load_moveit",
      [](const std::string& urdf, const std::string& srdf, const std::string& planning_scene,
         const std::string& request, const std::optional<std::string>& group) {
        const LoadOptions load = DefaultLoadOptions(std::nullopt, {});
        py::dict out;
        std::shared_ptr<const CompiledScene> scene;
        Config start, goal;
        MoveItRequest req;
        std::string group_name;
        {
          py::gil_scoped_release unlocked;
          const MoveItRobot robot = LoadMoveItRobot(urdf, srdf, load);
          MoveItPlanningScene ps;
          ps.source = planning_scene;
          if (!planning_scene.empty()) ps = LoadMoveItPlanningScene(planning_scene, load);
          if (!request.empty()) req = LoadMoveItRequest(request, load);
          group_name = group ? *group : req.group_name;
          if (group_name.empty()) throw InputError(request.empty() ? planning_scene : request, "group_name", "no planning group given");
          scene = std::make_shared<const CompiledScene>(CompileScene(
              MakeMoveItScene(robot, group_name, ps, request.empty() ? nullptr : &req.start_state, req.source, load)));
          start = MoveItStart(*scene, robot, ps, req);
          if (!request.empty()) goal = MoveItConfig(*scene, req.goal, req.source, "goal_constraints[0].joint_constraints");
        }
        out["scene"] = Handle(scene);
        out["group"] = group_name;
        out["start"] = start;
        out["goal"] = request.empty() ? py::object(py::none()) : py::cast(goal);
        out["allowed_planning_time"] = req.allowed_planning_time;
        return out;
      },
      py::arg("urdf"), py::arg("srdf"), py::arg("planning_scene") = "", py::arg("request") = "",
      py::arg("group") = py::none(),
      R"(A MoveIt problem: the robot of urdf + srdf, the world and robot state of a PlanningScene YAML
and a MotionPlanRequest YAML (group, start state, joint goal). Returns a dict: scene (an
adcc.Scene whose joints are the group's), group, start, goal (None without a request),
allowed_planning_time. Unsupported fields (octomaps, position constraints, ...) raise
adcc.SceneFileError naming the file and field (docs/moveit.md).)");
}

}  // namespace adcc::python
