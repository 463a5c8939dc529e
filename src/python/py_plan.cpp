// The module's Plan, Motion and Report, and a plan made from recorded joint targets (a
// demonstration's actions).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>

#include "core/input_error.h"
#include "grasps/grasp_set.h"
#include "io/plan_file.h"
#include "io/report_file.h"
#include "python/py_values.h"

namespace nr::py {

namespace {

const int kGrasps = static_cast<int>(GraspSet::paper().size());

// The arm and grasp a motion is about: its holder, or a handoff's receiver.
const HeldBy& actor(const Motion& m) { return m.isHandoff() ? m.receiver : m.held; }

pyb::array_t<double> motionJoints(const Motion& m) {
  pyb::array_t<double> q({static_cast<ssize_t>(m.trajectory.size()), ssize_t{2}, ssize_t{6}});
  for (size_t i = 0; i < m.trajectory.size(); ++i)
    for (int a = 0; a < 2; ++a)
      for (int j = 0; j < 6; ++j) q.mutable_at(i, a, j) = m.trajectory[i].q[a][j];
  return q;
}

void bindMotion(pyb::module_& m) {
  pyb::class_<Motion>(m, "Motion", "One motion of a plan and its time-stamped trajectory")
      .def_property_readonly("type", [](const Motion& x) { return std::string(x.typeName()); })
      .def_property_readonly("arm", [](const Motion& x) { return actor(x).arm; })
      .def_property_readonly("grasp", [](const Motion& x) { return actor(x).grasp; })
      .def_property_readonly(
          "giver", [](const Motion& x) { return std::make_pair(x.giver.arm, x.giver.grasp); })
      .def_readonly("throw_number", &Motion::throw_number)
      .def_property_readonly("t",
                             [](const Motion& x) {
                               std::vector<double> t;
                               for (const TrajectorySample& s : x.trajectory) t.push_back(s.t);
                               return pyb::array_t<double>(static_cast<ssize_t>(t.size()),
                                                           t.data());
                             })
      .def_property_readonly("q", &motionJoints)
      .def_property_readonly("jaw", [](const Motion& x) {
        pyb::array_t<double> jaw({static_cast<ssize_t>(x.trajectory.size()), ssize_t{2}});
        for (size_t i = 0; i < x.trajectory.size(); ++i)
          for (int a = 0; a < 2; ++a) jaw.mutable_at(i, a) = x.trajectory[i].jaw[a];
        return jaw;
      });
}

// A plan that commands the arms to recorded targets: sample 0 at t[0] from the recorded first
// state, sample i + 1 at t[i + 1] (one period on past the last) at actions[i], each with its
// instant's holder. One transfer motion: what it replays is the commands, not the plan's parts.
Plan planFromActions(const Scene& scene, const pyb::array_t<double>& t,
                     const pyb::array_t<double>& actions, const pyb::array_t<int>& holder,
                     const pyb::array_t<double>& first_state) {
  const ssize_t n = t.size();
  if (t.ndim() != 1 || n < 2 || actions.ndim() != 2 || actions.shape(0) != n ||
      actions.shape(1) != 14 || holder.ndim() != 2 || holder.shape(0) != n ||
      holder.shape(1) != 2 || first_state.ndim() != 1 || first_state.size() < 14)
    throw InputError(
        "Plan.from_actions", "actions",
        "needs t (n,), actions (n, 14), holder (n, 2) and a first state of at least 14 "
        "values, n >= 2");
  auto ta = t.unchecked<1>();
  for (ssize_t i = 1; i < n; ++i)
    if (!(ta(i) > ta(i - 1))) throw InputError("Plan.from_actions", "t", "must increase strictly");
  auto a = actions.unchecked<2>();
  auto h = holder.unchecked<2>();
  auto s0 = first_state.unchecked<1>();
  Motion motion;
  auto sample = [&](double time, auto value, ssize_t holder_row) {
    TrajectorySample s;
    s.t = time;
    for (int arm = 0; arm < 2; ++arm) {
      for (int j = 0; j < 6; ++j) s.q[arm][j] = value(7 * arm + j);
      s.jaw[arm] = value(7 * arm + 6);
      s.grasp[arm] =
          h(holder_row, arm) >= 0 && h(holder_row, arm) < kGrasps ? h(holder_row, arm) : -1;
      s.at_needle[arm] = true;  // replayed commands: jaw contact with the needle is not judged
    }
    motion.trajectory.push_back(s);
  };
  sample(
      ta(0), [&](int k) { return s0(k); }, 0);
  for (ssize_t i = 0; i < n; ++i) {
    const double next = i + 1 < n ? ta(i + 1) : ta(i) + (ta(i) - ta(i - 1));
    sample(
        next, [&](int k) { return a(i, k); }, std::min(i + 1, n - 1));
  }
  Plan plan;
  plan.scene = scene.model->path();
  plan.solved = true;
  for (const TrajectorySample* s : {&motion.trajectory.front(), &motion.trajectory.back()}) {
    const int arm = s->holder();
    if (arm == 0) throw InputError("Plan.from_actions", "holder", "nobody holds the needle");
    HybridState w;
    w.held = {arm, s->graspOf(arm)};
    w.needle = scene.world->needleFromJoints(arm, s->joints(arm), w.held.grasp);
    plan.waypoints.push_back(w);
  }
  motion.held = plan.waypoints.front().held;
  plan.motions.push_back(std::move(motion));
  return plan;
}

}  // namespace

void bindPlan(pyb::module_& m) {
  bindMotion(m);
  pyb::class_<Plan>(m, "Plan", "A plan file: waypoints and motions")
      .def_static(
          "load", [](const std::string& path) { return loadPlan(path, kGrasps); }, pyb::arg("path"))
      .def_static(
          "from_dict",
          [](const pyb::dict& d) { return parsePlan(pythonToJson(d), "plan dict", kGrasps); },
          pyb::arg("d"))
      .def_static("from_actions", &planFromActions, pyb::arg("scene"), pyb::arg("t"),
                  pyb::arg("actions"), pyb::arg("holder"), pyb::arg("first_state"))
      .def("save", [](const Plan& p, const std::string& path) { savePlan(path, p); })
      .def("to_dict", [](const Plan& p) { return jsonToPython(planToJson(p)); })
      .def_readonly("handoffs", &Plan::handoffs)
      .def_readonly("handoffs_needed", &Plan::handoffs_needed)
      .def_readonly("solved", &Plan::solved)
      .def_readonly("planning_time_s", &Plan::planning_time_s)
      .def_readonly("scene", &Plan::scene)
      .def_readonly("motions", &Plan::motions);
}

void bindReport(pyb::module_& m) {
  pyb::class_<RunReport, std::shared_ptr<RunReport>>(m, "Report", "An executed, judged run")
      .def_readonly("verified", &RunReport::verified)
      .def_property_readonly("failures", [](const RunReport& r) { return r.report.failures; })
      .def_property_readonly("errors",
                             [](const RunReport& r) {
                               pyb::dict all = jsonToPython(reportToJson(r.report));
                               pyb::dict errors;
                               if (!all.contains("execution")) return errors;
                               // Measured errors are floats; one not measured (null) is NaN.
                               const pyb::object nan = pyb::float_(std::nan(""));
                               for (auto [k, v] : pyb::dict(all["execution"]))
                                 if (pyb::isinstance<pyb::float_>(v))
                                   errors[k] = v;
                                 else if (v.is_none())
                                   errors[k] = nan;
                               return errors;
                             })
      .def_property_readonly("trace", &traceDict)
      .def_property_readonly("frames",
                             [](const RunReport& r) {
                               pyb::dict d;
                               for (const auto& [name, im] : r.frames)
                                 d[name.c_str()] = imageArray(im);
                               return d;
                             })
      .def("to_dict", [](const RunReport& r) { return jsonToPython(reportToJson(r.report)); });
}

}  // namespace nr::py
