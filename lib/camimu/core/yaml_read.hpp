// Reading YAML input files (configs, batch manifests, simulation configs) with errors that name
// the file, the line and the key: the one set of helpers every YAML reader uses.
#pragma once
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <set>
#include <string>

#include "camimu/core/errors.hpp"

namespace camimu::yaml_read {

// 1-based line of a node, 0 when unknown.
inline size_t line_of(const YAML::Node& n) { return n.Mark().line >= 0 ? static_cast<size_t>(n.Mark().line) + 1 : 0; }

// The text of a map key; InputError "keys must be plain names" for a sequence or map used as a
// key (`? [a, b]`), which yaml-cpp would otherwise report as a bad conversion.
std::string key_name(const YAML::Node& key, const std::string& source, const std::string& prefix);

// Rejects a non-map and every key outside `allowed`, at its own line, listing the allowed keys.
void check_keys(const YAML::Node& map, const std::string& source, const std::string& prefix,
                const std::set<std::string>& allowed);

// A scalar of type T, or InputError(source, line, field, "has the wrong type").
template <typename T>
T get(const YAML::Node& n, const std::string& source, const std::string& field) {
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(source, line_of(n), field, "has the wrong type");
  }
}

Eigen::Vector3d vec3(const YAML::Node& n, const std::string& source, const std::string& field);

// A 4x4 nested list (no check of the rotation block).
Eigen::Matrix4d mat4(const YAML::Node& n, const std::string& source, const std::string& field);

}  // namespace camimu::yaml_read
