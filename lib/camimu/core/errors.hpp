// Typed errors thrown by library code; app/ maps them to exit codes (docs/design.md §2).
#pragma once
#include <stdexcept>
#include <string>

namespace camimu {

// Bad input file content or bad config: exit code 2. what() reads
// "path:line: field 'name': message" (line and field omitted when unknown).
class InputError : public std::runtime_error {
 public:
  InputError(std::string path, size_t line, std::string field, const std::string& message);
  explicit InputError(const std::string& message);
  const std::string& path() const { return path_; }
  size_t line() const { return line_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

 private:
  std::string path_;
  size_t line_ = 0;
  std::string field_;
  std::string message_;
};

// Bad command line or option combination: exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The data cannot support a trustworthy calibration (too little motion, no
// overlap, solver failure): exit code 3.
class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Step 2's linear start found the free trajectory scale negative at every window: the trajectory
// does not accelerate enough against its noise, or its positions are misread (the pipeline then
// asks the readings diagnosis which reading fits).
class NegativeScaleError : public CalibrationError {
 public:
  using CalibrationError::CalibrationError;
};

// Broken invariant inside camimu: exit code 1.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

#define CAMIMU_CHECK(cond, msg)                                                              \
  do {                                                                                       \
    if (!(cond))                                                                             \
      throw ::camimu::InternalError(std::string(__FILE__) + ":" + std::to_string(__LINE__) + \
                                    ": check failed: " #cond ": " + (msg));                  \
  } while (0)

}  // namespace camimu
