#include "camimu/core/errors.hpp"

namespace camimu {
namespace {
std::string format_input_error(const std::string& path, size_t line, const std::string& field,
                               const std::string& message) {
  std::string out = path;
  if (line > 0) out += ":" + std::to_string(line);
  out += ": ";
  if (!field.empty()) out += "field '" + field + "': ";
  out += message;
  return out;
}
}  // namespace

InputError::InputError(std::string path, size_t line, std::string field, const std::string& message)
    : std::runtime_error(format_input_error(path, line, field, message)),
      path_(std::move(path)),
      line_(line),
      field_(std::move(field)),
      message_(message) {}

InputError::InputError(const std::string& message) : std::runtime_error(message), message_(message) {}

}  // namespace camimu
