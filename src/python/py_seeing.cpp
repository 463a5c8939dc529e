// The module's view through the endoscope: a state's held grasp (with its offset), the stereo
// pair of pictures of it, the needle tracker's estimate from a pair, and the holder's joints.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "core/input_error.h"
#include "grasps/grasp_capture.h"
#include "perception/needle_tracker.h"
#include "python/py_values.h"
#include "rendering/stereo_camera.h"
#include "scene/scene_query.h"
#include "world/problem_states.h"

namespace nr::py {

HeldTruth resolveHeld(const World& world, const PyState& state) {
  SceneQuery query(world.scene);
  const HybridState nominal = resolveState(world, query, state.spec, "State", "state");
  HeldTruth h;
  h.held = nominal.held;
  h.grasp = offsetGrasp(world.grasps[h.held.grasp].needle_in_tip, state.slide_mm / 1000,
                        state.roll_deg * kDegToRad);
  const Pose& base = world.base(h.held.arm);
  if (state.spec.joints) {
    h.sample =
        world.holding(h.held, *state.spec.joints, heldNeedle(base, *state.spec.joints, h.grasp));
    return h;
  }
  // The needle where the state puts it, held with the grasp really held.
  const IkResult ik = PsmKinematics::inverse(base.inverse() * nominal.needle * h.grasp.inverse());
  if (!ik.ok())
    throw InputError("State", "grasp_offset",
                     "PSM" + std::to_string(h.held.arm) +
                         " cannot hold the needle there with the grasp moved so: " + describe(ik));
  h.sample = world.holding(h.held, ik.q, nominal.needle);
  return h;
}

OwnedData posedData(const Scene& scene, const PyState& state) {
  const HeldTruth h = resolveHeld(*scene.world, state);
  OwnedData d = makeData(scene.model->model());
  writeSample(*scene.model, h.sample, d->qpos);
  mj_forward(scene.model->model(), d.get());
  return d;
}

namespace {

using SceneArg = std::shared_ptr<Scene>;
using Size = std::pair<int, int>;
using Picture = pyb::array_t<uint8_t, pyb::array::c_style | pyb::array::forcecast>;

Image pictureOf(const Picture& a, const char* field) {
  if (a.ndim() != 3 || a.shape(2) != 3)
    throw InputError("estimate_grasp", field, "must be an (H, W, 3) uint8 picture");
  Image img;
  img.height = static_cast<int>(a.shape(0));
  img.width = static_cast<int>(a.shape(1));
  img.rgb.assign(a.data(), a.data() + a.size());
  return img;
}

pyb::tuple renderStereo(const SceneArg& scene, const PyState& state, Size size, double noise,
                        unsigned seed) {
  if (!(noise >= 0 && noise <= 64))
    throw InputError("render_stereo", "noise", "must be a sigma in [0, 64] on the 0-255 scale");
  StereoPair p;
  {
    pyb::gil_scoped_release release;
    const OwnedData d = posedData(*scene, state);
    try {
      StereoCamera camera(scene->model, size.first, size.second, noise, seed);
      p = camera.take(d.get());
    } catch (const std::invalid_argument& e) {
      throw InputError("render_stereo", "size", e.what());
    }
  }
  return pyb::make_tuple(imageArray(p.left), imageArray(p.right));
}

pyb::dict estimateGrasp(const SceneArg& scene, const Picture& left, const Picture& right, int arm,
                        const Joints& joints, int grasp) {
  const World& world = *scene->world;
  if (arm != 1 && arm != 2) throw InputError("estimate_grasp", "arm", "must be 1 or 2");
  if (grasp < 0 || grasp >= static_cast<int>(world.grasps.size()))
    throw InputError("estimate_grasp", "grasp", "must be a grasp index of the set");
  const StereoPair pair{pictureOf(left, "left"), pictureOf(right, "right")};
  if (pair.left.width != pair.right.width || pair.left.height != pair.right.height)
    throw InputError("estimate_grasp", "right", "must be the size of left");
  GraspEstimate e;
  {
    pyb::gil_scoped_release release;
    const Pose expected = world.grasps[grasp].needle_in_tip;
    const WorldSample arms =
        world.holding(HeldBy{arm, grasp}, joints, heldNeedle(world.base(arm), joints, expected));
    try {
      NeedleTracker tracker(scene->model, pair.left.width, pair.left.height);
      e = tracker.estimate(pair, arms, arm, expected);
    } catch (const std::invalid_argument& err) {
      throw InputError("estimate_grasp", "left", err.what());
    }
  }
  const Eigen::Quaterniond q(e.needle.rotation());
  pyb::dict out;
  out["seen"] = e.seen;
  out["why_not"] = e.why_not;
  out["slide_mm"] = e.slide_m * 1000;
  out["roll_deg"] = e.roll_rad * kRadToDeg;
  out["needle"] = pyb::make_tuple(Eigen::Vector3d(e.needle.translation()),
                                  Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()));
  out["slide_decided"] = e.slide_decided;
  out["roll_decided"] = e.roll_decided;
  out["residual_px"] = e.residual_px;
  out["seen_fraction"] = e.seen_fraction;
  out["time_s"] = e.time_s;
  return out;
}

Joints jointsOf(const SceneArg& scene, const PyState& state) {
  return resolveHeld(*scene->world, state).sample.joints(state.spec.arm);
}

}  // namespace

void bindSeeing(pyb::module_& m) {
  using pyb::arg;
  m.def("_render_stereo", &renderStereo, arg("scene").none(false), arg("state"), arg("size"),
        arg("noise"), arg("seed"));
  m.def("_estimate_grasp", &estimateGrasp, arg("scene").none(false), arg("left"), arg("right"),
        arg("arm"), arg("joints"), arg("grasp"));
  m.def("_joints_of", &jointsOf, arg("scene").none(false), arg("state"));
}

}  // namespace nr::py
