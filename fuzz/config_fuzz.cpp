// libFuzzer target: YAML::Load + apply_config_yaml over arbitrary bytes. A YAML exception (the
// text is not YAML, or a node has an unexpected type) and camimu::InputError are the expected
// rejections; crashes, sanitizer reports, other exceptions and hangs are findings.
// Note: a YAML::Exception escaping apply_config_yaml (not wrapped into InputError) makes the CLI
// exit 1 ("internal error") instead of 2; set CAMIMU_FUZZ_CONFIG_STRICT=1 to treat it as a finding.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/pipeline/config.hpp"

namespace {
bool g_strict = false;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  camimu::log::set_level(camimu::log::Level::quiet);
  const char* strict = std::getenv("CAMIMU_FUZZ_CONFIG_STRICT");
  g_strict = strict != nullptr && std::string(strict) == "1";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return 0;  // not YAML: load_calibrate_config turns this into InputError
  }
  camimu::CalibrateConfig config;
  try {
    camimu::apply_config_yaml(root, "fuzz.yaml", "/fuzz/base", config);
  } catch (const camimu::InputError&) {
  } catch (const YAML::Exception&) {
    if (g_strict) std::abort();
  }
  return 0;
}
