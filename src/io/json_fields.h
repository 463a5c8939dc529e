// Owns strict reading of JSON fields: each getter names the file and the field path in its
// error (InputError) and refuses wrong types, NaN/Inf and out-of-range values.
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "core/input_error.h"
#include "kinematics/psm_kinematics.h"
#include "kinematics/se3.h"

namespace nr {

class JsonReader {
 public:
  explicit JsonReader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  // Parses a whole file; throws InputError for a missing file or a syntax error with its place.
  nlohmann::json parseFile() const;
  nlohmann::json parseText(const std::string& text) const;

  const nlohmann::json& object(const nlohmann::json& j, const std::string& path) const;
  const nlohmann::json& array(const nlohmann::json& j, const std::string& path, size_t size) const;
  double number(const nlohmann::json& j, const std::string& path) const;
  long integer(const nlohmann::json& j, const std::string& path, long lo, long hi) const;
  std::string string(const nlohmann::json& j, const std::string& path) const;
  bool boolean(const nlohmann::json& j, const std::string& path) const;
  // A field of an object: throws when missing.
  const nlohmann::json& field(const nlohmann::json& obj, const std::string& path,
                              const std::string& key) const;
  // Refuses keys outside `known` (a typo would otherwise be silently ignored).
  void onlyKnownKeys(const nlohmann::json& obj, const std::string& path,
                     const std::set<std::string>& known) const;

  Joints joints(const nlohmann::json& j, const std::string& path) const;
  // Three finite numbers.
  Eigen::Vector3d point(const nlohmann::json& j, const std::string& path) const;
  PoseData pose(const nlohmann::json& j, const std::string& path) const;
  [[noreturn]] void fail(const std::string& path, const std::string& reason) const {
    throw InputError(file_, path, reason);
  }

 private:
  std::string file_;
};

// A measured number as JSON: null when it is NaN or infinite (JSON has neither).
nlohmann::json finiteOrNull(double v);

nlohmann::json toJson(const PoseData& p);
nlohmann::json toJson(const Joints& q);
nlohmann::json toJson(const Eigen::Vector3d& p);

}  // namespace nr
