// SHA-256 of a file (FIPS 180-4), to record exactly which inputs produced a result.
#pragma once
#include <string>
#include <string_view>

namespace camimu {
std::string sha256_hex(std::string_view data);
// Hex digest of a file's bytes; throws InputError if it cannot be read.
std::string sha256_file(const std::string& path);
}  // namespace camimu
