#include "python/py_values.h"

#include <pybind11/stl.h>

#include <limits>

#include "core/input_error.h"
#include "grasps/grasp_set.h"
#include "io/plan_file.h"
#include "io/problem_file.h"
#include "io/report_file.h"
#include "scene/scene_model.h"

namespace nr::py {

std::shared_ptr<Scene> Scene::load(const std::string& path) {
  auto s = std::make_shared<Scene>();
  s->model = SceneModel::load(path);
  s->world = std::make_shared<const World>(s->model, GraspSet::paper());
  return s;
}

Scene::Lease::Lease(Scene& scene, const PlannerConfig& config, bool execute)
    : scene_(scene), key_(config.planner_threads, execute) {
  // Only the default configuration is pooled: its planner threads are all that differ.
  {
    std::lock_guard<std::mutex> lock(scene_.mutex_);
    auto& idle = scene_.idle_[key_];
    if (!idle.empty()) {
      pipeline_ = std::move(idle.back());
      idle.pop_back();
    }
  }
  if (!pipeline_) pipeline_ = std::make_unique<Pipeline>(*scene_.world, config, execute);
}

Scene::Lease::~Lease() {
  std::lock_guard<std::mutex> lock(scene_.mutex_);
  scene_.idle_[key_].push_back(std::move(pipeline_));
}

pyb::array_t<uint8_t> imageArray(const Image& image) {
  pyb::array_t<uint8_t> a({image.height, image.width, 3});
  std::copy(image.rgb.begin(), image.rgb.end(), a.mutable_data());
  return a;
}

namespace {

// Per trace sample, one row of `width` doubles filled by `fill`.
template <class Fill>
pyb::array_t<double> rows(const std::vector<TraceSample>& trace, std::vector<ssize_t> shape,
                          const Fill& fill) {
  shape.insert(shape.begin(), static_cast<ssize_t>(trace.size()));
  pyb::array_t<double> a(shape);
  double* out = a.mutable_data();
  const ssize_t width = a.size() / std::max<ssize_t>(1, static_cast<ssize_t>(trace.size()));
  for (const TraceSample& s : trace) {
    fill(s, out);
    out += width;
  }
  return a;
}

void fillJoints(const Joints (&q)[2], double* out) {
  for (int a = 0; a < 2; ++a)
    for (int j = 0; j < 6; ++j) out[6 * a + j] = q[a][j];
}

}  // namespace

pyb::dict traceDict(const RunReport& r) {
  const std::vector<TraceSample>& tr = r.trace;
  pyb::dict d;
  d["t"] = rows(tr, {}, [](const TraceSample& s, double* o) { o[0] = s.t; });
  d["q"] = rows(tr, {2, 6}, [](const TraceSample& s, double* o) { fillJoints(s.q, o); });
  d["jaw"] = rows(tr, {2}, [](const TraceSample& s, double* o) {
    o[0] = s.jaw[0];
    o[1] = s.jaw[1];
  });
  d["needle"] = rows(tr, {7}, [](const TraceSample& s, double* o) {
    for (int i = 0; i < 3; ++i) o[i] = s.needle_pos[i];
    o[3] = s.needle_quat.w();
    o[4] = s.needle_quat.x();
    o[5] = s.needle_quat.y();
    o[6] = s.needle_quat.z();
  });
  pyb::array_t<int> holder({static_cast<ssize_t>(tr.size()), ssize_t{2}});
  for (size_t i = 0; i < tr.size(); ++i)
    for (int a = 0; a < 2; ++a) holder.mutable_at(i, a) = tr[i].grasp[a];
  d["holder"] = holder;
  d["q_target"] =
      rows(tr, {2, 6}, [](const TraceSample& s, double* o) { fillJoints(s.target_q, o); });
  d["jaw_target"] = rows(tr, {2}, [](const TraceSample& s, double* o) {
    o[0] = s.target_jaw[0];
    o[1] = s.target_jaw[1];
  });
  if (!r.trace_thread.empty() && r.trace_thread.size() == tr.size()) {
    pyb::array_t<double> thread(
        {static_cast<ssize_t>(tr.size()), ssize_t{kTraceThreadSegments + 1}, ssize_t{3}});
    double* out = thread.mutable_data();
    for (const std::vector<Eigen::Vector3d>& points : r.trace_thread)
      for (int k = 0; k <= kTraceThreadSegments; ++k)
        for (int i = 0; i < 3; ++i)
          *out++ = size_t(k) < points.size() ? points[size_t(k)][i]
                                             : std::numeric_limits<double>::quiet_NaN();
    d["thread"] = thread;
  }
  for (const auto& [camera, pictures] : r.trace_images) {
    if (pictures.empty()) continue;
    const Image& first = pictures.front();
    pyb::array_t<uint8_t> images({static_cast<ssize_t>(pictures.size()), ssize_t{first.height},
                                  ssize_t{first.width}, ssize_t{3}});
    uint8_t* out = images.mutable_data();
    for (const Image& im : pictures) out = std::copy(im.rgb.begin(), im.rgb.end(), out);
    if (!d.contains("image")) d["image"] = images;
    if (r.trace_images.size() > 1) d[("image_" + camera).c_str()] = images;
  }
  return d;
}

pyb::object valueObject(const Value& v) {
  if (const bool* b = v.as<bool>()) return pyb::bool_(*b);
  if (const long long* i = v.as<long long>()) return pyb::int_(*i);
  if (const double* d = v.as<double>()) return pyb::float_(*d);
  if (const std::string* s = v.as<std::string>()) return pyb::str(*s);
  if (const ValueList* l = v.as<ValueList>()) {
    pyb::list out;
    for (const Value& e : *l) out.append(valueObject(e));
    return std::move(out);
  }
  if (const Record* r = v.as<Record>()) return recordDict(*r);
  return pyb::none();
}

pyb::dict recordDict(const Record& r) {
  pyb::dict d;
  for (const auto& [name, value] : r) d[name.c_str()] = valueObject(value);
  return d;
}

Value objectValue(const pyb::handle& h) {
  // bool before int: Python's bool is an int.
  if (pyb::isinstance<pyb::bool_>(h)) return h.cast<bool>();
  if (pyb::isinstance<pyb::int_>(h)) return h.cast<long long>();
  if (pyb::isinstance<pyb::float_>(h)) return h.cast<double>();
  if (pyb::isinstance<pyb::str>(h)) return h.cast<std::string>();
  if (pyb::isinstance<pyb::dict>(h)) return dictRecord(h.cast<pyb::dict>());
  if (pyb::isinstance<pyb::list>(h) || pyb::isinstance<pyb::tuple>(h)) {
    ValueList out;
    for (const pyb::handle& e : h) out.push_back(objectValue(e));
    return out;
  }
  return {};
}

Record dictRecord(const pyb::dict& d) {
  Record r;
  for (const auto& [k, v] : d) r.emplace_back(k.cast<std::string>(), objectValue(v));
  return r;
}

pyb::object jsonToPython(const std::string& text) {
  return pyb::module_::import("json").attr("loads")(text);
}

std::string pythonToJson(const pyb::handle& value) {
  return pyb::module_::import("json").attr("dumps")(value).cast<std::string>();
}

}  // namespace nr::py
