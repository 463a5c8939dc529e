// Owns the values the Python module hands out, as plain C++ around the library's own types: a
// loaded scene with its world, an executed run's report with its trace and pictures, and their
// conversions to numpy arrays and to the files' dicts. No logic of planning or execution lives
// here: that is the layers below.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "core/plan.h"
#include "core/problem.h"
#include "core/record.h"
#include "core/report.h"
#include "pipeline/pipeline.h"
#include "rendering/png_io.h"
#include "simulation/trace_recorder.h"
#include "world/world.h"

namespace nr::py {

namespace pyb = pybind11;

// A State as Python gives it: the file's state, with the grasp really held moved from the one it
// names by `slide_mm` along the wire and `roll_deg` about it (grasp_offset).
struct PyState {
  StateSpec spec;
  double slide_mm = 0, roll_deg = 0;
};
// A State as the world has it: both arms (the other at home), the needle, and the grasp held.
struct HeldTruth {
  WorldSample sample;
  HeldBy held;
  Pose grasp = Pose::Identity();  // the needle in the holder's tool tip, as really held
};
// InputError naming the State's field when it is not a valid state of `world`.
HeldTruth resolveHeld(const World& world, const PyState& state);

// A scene file loaded once: its model, the world the planner and the checks ask, and the
// pipelines its calls have finished with. Making a pipeline (its planner's spaces and caches,
// its executor's copy of the model) costs about as much as a solve, so a call borrows an idle
// one, as each benchmark thread keeps its own; a call has one to itself, so two Python threads
// never share one. A pipeline's result depends on its problem and seed alone.
class Scene {
 public:
  static std::shared_ptr<Scene> load(const std::string& path);
  std::shared_ptr<const SceneModel> model;
  std::shared_ptr<const World> world;

  // A pipeline of `config`'s planner threads, executing or not, for one call.
  class Lease {
   public:
    Lease(Scene& scene, const PlannerConfig& config, bool execute);
    ~Lease();
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    Pipeline& operator*() const { return *pipeline_; }
    Pipeline* operator->() const { return pipeline_.get(); }

   private:
    Scene& scene_;
    std::pair<int, bool> key_;
    std::unique_ptr<Pipeline> pipeline_;
  };

 private:
  std::mutex mutex_;
  // Declared after the world they refer to: destroyed before it.
  std::map<std::pair<int, bool>, std::vector<std::unique_ptr<Pipeline>>> idle_;
};

// An executed run: what report.json holds, the run recorded at its rate, and the pictures
// asked for (key frames by name; one picture per trace sample, of each camera asked for).
struct RunReport {
  Report report;
  bool verified = false;
  std::vector<TraceSample> trace;
  std::vector<std::pair<std::string, std::vector<Image>>> trace_images;  // by camera
  // With the thread, per trace sample: its points from the needle's tail to the far end,
  // kTraceThreadSegments + 1 of them evenly along it (the first samples, before the thread's
  // first step, as after it).
  std::vector<std::vector<Eigen::Vector3d>> trace_thread;
  std::map<std::string, Image> frames;
};
inline constexpr int kTraceThreadSegments = 50;

// The errors the tools exit with, as Python exceptions: InputError (exit 2), NoPlan (exit 3),
// VerificationFailed (exit 1, from run() only).
struct NoPlan : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct VerificationFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The scene's data at `state` (kinematics and positions computed), as pictures are drawn of it.
OwnedData posedData(const Scene& scene, const PyState& state);
// An (H, W, 3) uint8 array.
pyb::array_t<uint8_t> imageArray(const Image& image);
// The trace as a dict of arrays: t (n,), q (n,2,6), jaw (n,2), needle (n,7: position, wxyz),
// holder (n,2: the grasp each arm holds, -1 none), q_target (n,2,6), jaw_target (n,2), and
// with pictures image (n,H,W,3) (of the first camera) and, for a stereo pair, image_CAMERA of
// each.
pyb::dict traceDict(const RunReport& r);
// A record (core/record.h) as plain Python data, and back: a record a dict, a list a list, null
// None; numbers, flags and texts as they are.
pyb::object valueObject(const Value& v);
pyb::dict recordDict(const Record& r);
Value objectValue(const pyb::handle& h);
Record dictRecord(const pyb::dict& d);
// A JSON text as Python objects, through the json module.
pyb::object jsonToPython(const std::string& text);
std::string pythonToJson(const pyb::handle& value);

void bindValues(pyb::module_& m);
void bindRuns(pyb::module_& m);
void bindSweep(pyb::module_& m);
void bindSeeing(pyb::module_& m);

}  // namespace nr::py
