#include "io/json_fields.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/input_file.h"

namespace nr {

using nlohmann::json;

json JsonReader::parseFile() const { return parseText(readInputFile(file_)); }

json JsonReader::parseText(const std::string& text) const {
  try {
    // Nesting is bounded so that hostile input cannot exhaust the stack.
    int depth = 0, max_depth = 0;
    bool in_string = false, escaped = false;
    for (char c : text) {
      if (in_string) {
        if (escaped)
          escaped = false;
        else if (c == '\\')
          escaped = true;
        else if (c == '"')
          in_string = false;
        continue;
      }
      if (c == '"')
        in_string = true;
      else if (c == '[' || c == '{')
        max_depth = std::max(max_depth, ++depth);
      else if (c == ']' || c == '}')
        --depth;
    }
    if (max_depth > 64) fail("", "JSON nested deeper than 64 levels");
    // A key given twice in one object would otherwise keep one of the two silently.
    std::vector<std::set<std::string>> seen;
    std::vector<std::string> keys;  // the key path down to the object being read
    const json::parser_callback_t refuse_duplicates = [&](int, json::parse_event_t event,
                                                          json& parsed) {
      switch (event) {
        case json::parse_event_t::object_start:
          seen.emplace_back();
          keys.emplace_back();
          break;
        case json::parse_event_t::key: {
          const std::string key = parsed.get<std::string>();
          std::string path;
          for (size_t i = 0; i + 1 < keys.size(); ++i)
            if (!keys[i].empty()) path += keys[i] + ".";
          path += key;
          if (!seen.back().insert(key).second) fail(path, "is given twice");
          keys.back() = key;
          break;
        }
        case json::parse_event_t::object_end:
          seen.pop_back();
          keys.pop_back();
          break;
        default:
          break;
      }
      return true;
    };
    return json::parse(text, refuse_duplicates);
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for numbers past double's range (found by the fuzzer).
    fail("", std::string("not valid JSON: ") + e.what());
  }
}

const json& JsonReader::object(const json& j, const std::string& path) const {
  if (!j.is_object()) fail(path, "must be an object");
  return j;
}

const json& JsonReader::array(const json& j, const std::string& path, size_t size) const {
  if (!j.is_array()) fail(path, "must be an array");
  if (size != 0 && j.size() != size)
    fail(path, "must have " + std::to_string(size) + " elements, has " + std::to_string(j.size()));
  return j;
}

double JsonReader::number(const json& j, const std::string& path) const {
  if (!j.is_number()) fail(path, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, "must be finite");
  return v;
}

long JsonReader::integer(const json& j, const std::string& path, long lo, long hi) const {
  if (!j.is_number_integer()) fail(path, "must be an integer");
  if (j.is_number_unsigned() && j.get<unsigned long long>() > static_cast<unsigned long long>(hi))
    fail(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  const long long v = j.get<long long>();
  if (v < lo || v > hi)
    fail(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], is " +
                   std::to_string(v));
  return static_cast<long>(v);
}

std::string JsonReader::string(const json& j, const std::string& path) const {
  if (!j.is_string()) fail(path, "must be a string");
  return j.get<std::string>();
}

bool JsonReader::boolean(const json& j, const std::string& path) const {
  if (!j.is_boolean()) fail(path, "must be true or false");
  return j.get<bool>();
}

const json& JsonReader::field(const json& obj, const std::string& path,
                              const std::string& key) const {
  const std::string full = path.empty() ? key : path + "." + key;
  auto it = obj.find(key);
  if (it == obj.end()) fail(full, "is missing");
  return *it;
}

void JsonReader::onlyKnownKeys(const json& obj, const std::string& path,
                               const std::set<std::string>& known) const {
  for (auto it = obj.begin(); it != obj.end(); ++it)
    if (!known.count(it.key()))
      fail(path.empty() ? it.key() : path + "." + it.key(), "is not a known field");
}

Joints JsonReader::joints(const json& j, const std::string& path) const {
  array(j, path, 6);
  Joints q;
  for (int i = 0; i < 6; ++i)
    q[i] = number(j[static_cast<size_t>(i)], path + "[" + std::to_string(i) + "]");
  return q;
}

PoseData JsonReader::pose(const json& j, const std::string& path) const {
  object(j, path);
  onlyKnownKeys(j, path, {"position", "orientation_wxyz"});
  PoseData p;
  const json& pos = array(field(j, path, "position"), path + ".position", 3);
  for (int i = 0; i < 3; ++i)
    p.position[i] =
        number(pos[static_cast<size_t>(i)], path + ".position[" + std::to_string(i) + "]");
  const json& q = array(field(j, path, "orientation_wxyz"), path + ".orientation_wxyz", 4);
  for (int i = 0; i < 4; ++i)
    p.orientation_wxyz[i] =
        number(q[static_cast<size_t>(i)], path + ".orientation_wxyz[" + std::to_string(i) + "]");
  const double n = p.orientation_wxyz.norm();
  if (!(n > 1e-9)) fail(path + ".orientation_wxyz", "quaternion has zero length");
  if (!std::isfinite(n)) fail(path + ".orientation_wxyz", "quaternion is not finite");
  p.orientation_wxyz /= n;
  if (p.position.norm() > 10.0) fail(path + ".position", "is more than 10 m from the origin");
  return p;
}

json finiteOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json toJson(const PoseData& p) {
  return json{{"position", {p.position[0], p.position[1], p.position[2]}},
              {"orientation_wxyz",
               {p.orientation_wxyz[0], p.orientation_wxyz[1], p.orientation_wxyz[2],
                p.orientation_wxyz[3]}}};
}

json toJson(const Joints& q) {
  json a = json::array();
  for (int i = 0; i < 6; ++i) a.push_back(q[i]);
  return a;
}

Eigen::Vector3d JsonReader::point(const json& j, const std::string& path) const {
  const json& a = array(j, path, 3);
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i)
    p[i] = number(a[static_cast<size_t>(i)], path + "[" + std::to_string(i) + "]");
  return p;
}

json toJson(const Eigen::Vector3d& p) { return json{p.x(), p.y(), p.z()}; }

}  // namespace nr
