// The module's value types: Scene, Problem, State, Plan and its Motions, Report.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>

#include "core/input_error.h"
#include "grasps/grasp_set.h"
#include "io/plan_file.h"
#include "io/report_file.h"
#include "python/py_values.h"
#include "scene/scene_model.h"
#include "tasks/goals.h"

namespace nr::py {

namespace {

const int kGrasps = static_cast<int>(GraspSet::paper().size());

void bindProblem(pyb::module_& m) {
  pyb::class_<Problem>(m, "Problem", "A problem file: start, goal (a state, a stitch or a suture)")
      .def_static(
          "load", [](const std::string& path) { return readProblem(path); }, pyb::arg("path"))
      .def_static(
          "from_dict",
          [](const pyb::dict& d, const std::string& base_dir) {
            // A relative scene is read against base_dir, as a file's is against its folder.
            const std::string name =
                base_dir.empty() ? "problem dict"
                                 : (std::filesystem::path(base_dir) / "problem dict").string();
            return readProblemText(pythonToJson(d), name);
          },
          pyb::arg("d"), pyb::arg("base_dir") = "")
      .def("to_dict", [](const Problem& p) { return jsonToPython(problemText(p)); })
      .def("save", [](const Problem& p, const std::string& path) { writeProblem(path, p); })
      .def_readonly("file", &Problem::file)
      .def_readonly("scene", &Problem::scene)
      .def_readwrite("seed", &Problem::seed)
      .def_readwrite("time_limit", &Problem::time_limit_s)
      .def_property_readonly("kind", [](const Problem& p) { return std::string(p.goal->task()); })
      .def("__repr__", [](const Problem& p) {
        return "<needle_regrasp.Problem " + (p.file.empty() ? std::string("(made)") : p.file) + ">";
      });
}

void bindState(pyb::module_& m) {
  pyb::class_<PyState>(m, "State", "Who holds the needle how: its pose, or the holder's joints")
      .def(pyb::init([](int arm, int grasp,
                        std::optional<std::pair<Eigen::Vector3d, Eigen::Vector4d>> needle,
                        std::optional<Joints> joints,
                        std::optional<std::pair<double, double>> grasp_offset) {
             if (arm != 1 && arm != 2) throw InputError("State", "arm", "must be 1 or 2");
             if (grasp < 0 || grasp >= kGrasps)
               throw InputError("State", "grasp",
                                "must be a grasp index in [0, " + std::to_string(kGrasps) + ")");
             if (needle.has_value() == joints.has_value())
               throw InputError("State", "needle", "give exactly one of needle and joints");
             PyState s;
             s.spec.arm = arm;
             s.spec.grasp = grasp;
             if (needle) s.spec.needle = PoseData{needle->first, needle->second};
             s.spec.joints = joints;
             if (grasp_offset) {
               // As far as a closure can put a grasp: within the tracker's widest search.
               if (!(std::abs(grasp_offset->first) <= 5 && std::abs(grasp_offset->second) <= 90))
                 throw InputError("State", "grasp_offset",
                                  "must be (slide_mm, roll_deg) within 5 mm and 90 deg");
               s.slide_mm = grasp_offset->first;
               s.roll_deg = grasp_offset->second;
             }
             return s;
           }),
           pyb::kw_only(), pyb::arg("arm"), pyb::arg("grasp"), pyb::arg("needle") = pyb::none(),
           pyb::arg("joints") = pyb::none(), pyb::arg("grasp_offset") = pyb::none())
      .def_property_readonly("arm", [](const PyState& s) { return s.spec.arm; })
      .def_property_readonly("grasp", [](const PyState& s) { return s.spec.grasp; })
      .def_property_readonly(
          "grasp_offset", [](const PyState& s) { return std::make_pair(s.slide_mm, s.roll_deg); });
}

}  // namespace

void bindPlan(pyb::module_& m);
void bindReport(pyb::module_& m);

void bindValues(pyb::module_& m) {
  pyb::class_<Scene, std::shared_ptr<Scene>>(m, "Scene", "A scene file (MJCF) and its world")
      .def(pyb::init(&Scene::load), pyb::arg("path"))
      .def_property_readonly("path", [](const Scene& s) { return s.model->path(); })
      .def_property_readonly("cameras", [](const Scene& s) {
        std::vector<std::string> names;
        const mjModel* m = s.model->model();
        for (int i = 0; i < m->ncam; ++i) names.emplace_back(mj_id2name(m, mjOBJ_CAMERA, i));
        return names;
      });
  bindProblem(m);
  bindState(m);
  bindPlan(m);
  bindReport(m);
}

}  // namespace nr::py
