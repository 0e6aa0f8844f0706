// YAML reading helpers (yaml_read.hpp).
#include "camimu/core/yaml_read.hpp"

namespace camimu::yaml_read {

std::string key_name(const YAML::Node& key, const std::string& source, const std::string& prefix) {
  if (!key.IsScalar()) throw InputError(source, line_of(key), prefix, "keys must be plain names");
  return key.Scalar();
}

void check_keys(const YAML::Node& map, const std::string& source, const std::string& prefix,
                const std::set<std::string>& allowed) {
  if (!map.IsMap()) throw InputError(source, line_of(map), prefix.empty() ? "(top level)" : prefix, "expected a map");
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = key_name(it->first, source, prefix);
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(source, line_of(it->first), prefix + key, "unknown key (allowed here: " + list + ")");
    }
  }
}

Eigen::Vector3d vec3(const YAML::Node& n, const std::string& source, const std::string& field) {
  if (!n.IsSequence() || n.size() != 3) throw InputError(source, line_of(n), field, "expected a list of 3 numbers");
  return Eigen::Vector3d(get<double>(n[0], source, field), get<double>(n[1], source, field),
                         get<double>(n[2], source, field));
}

Eigen::Matrix4d mat4(const YAML::Node& n, const std::string& source, const std::string& field) {
  if (!n.IsSequence() || n.size() != 4) throw InputError(source, line_of(n), field, "expected a 4x4 nested list");
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r) {
    if (!n[r].IsSequence() || n[r].size() != 4)
      throw InputError(source, line_of(n[r]), field, "expected a 4x4 nested list");
    for (int c = 0; c < 4; ++c) T(r, c) = get<double>(n[r][c], source, field);
  }
  return T;
}

}  // namespace camimu::yaml_read
