#pragma once
// The strict JSON object view of scenes and recorded sessions (common/json_reader.hpp), with the
// vector fields the model's files hold: 2D material points and 3D world points or colours.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

#include "papercraft/common/json_reader.hpp"

namespace papercraft::model {

using json = nlohmann::ordered_json;

/// A scene or session object: typed getters that name the field in errors, and finish() to
/// reject a field nobody read (a typo in a hand-written log is caught, not ignored).
class JsonObject : public StrictJsonObject<json> {
 public:
  JsonObject(const json& value, std::string where) : StrictJsonObject(value, std::move(where)) {}

  Eigen::Vector2d vec2(const std::string& key) { return as_vec2(at(key), key); }
  Eigen::Vector3d vec3(const std::string& key) { return as_vec3(at(key), key); }
  Eigen::Vector2d vec2_or(const std::string& key, const Eigen::Vector2d& fallback) {
    const json* v = find(key);
    return v ? as_vec2(*v, key) : fallback;
  }
  Eigen::Vector3d vec3_or(const std::string& key, const Eigen::Vector3d& fallback) {
    const json* v = find(key);
    return v ? as_vec3(*v, key) : fallback;
  }
  Eigen::Vector2d as_vec2(const json& v, const std::string& key) const {
    const auto xy = as_numbers<2>(v, key);
    return {xy[0], xy[1]};
  }
  Eigen::Vector3d as_vec3(const json& v, const std::string& key) const {
    const auto xyz = as_numbers<3>(v, key);
    return {xyz[0], xyz[1], xyz[2]};
  }
  /// The scene and session quote of a value: its dump, cut to 57 characters and "..." when it
  /// is longer than 60.
  static std::string describe(const json& value) { return quote_json(value, 60, 57); }
};

}  // namespace papercraft::model
