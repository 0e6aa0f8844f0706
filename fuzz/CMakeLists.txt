# libFuzzer targets (docs/hardening.md). Only in a clang build dir configured with
# -DCAMIMU_BUILD_FUZZ=ON (`make fuzz` does that in build-fuzz); build them by name there.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CAMIMU_BUILD_FUZZ=ON needs clang: configure with CC=clang CXX=clang++")
endif()

set(CAMIMU_FUZZ_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# The libraries under test get coverage instrumentation and the sanitizers; whatever links
# them links the sanitizer runtimes.
foreach(lib camimu_core camimu_io)
  # -Wno-unknown-warning-option: camimu_warnings passes GCC's -Wno-maybe-uninitialized.
  target_compile_options(${lib} PRIVATE ${CAMIMU_FUZZ_SANITIZE} -fsanitize=fuzzer-no-link -g -Wno-unknown-warning-option)
  target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
endforeach()

function(camimu_fuzzer name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_compile_options(${name} PRIVATE ${CAMIMU_FUZZ_SANITIZE} -fsanitize=fuzzer -g)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE camimu::io camimu::core)
  camimu_warnings(${name})
  target_compile_options(${name} PRIVATE -Wno-unknown-warning-option)
endfunction()

camimu_fuzzer(imu_csv_fuzz)
camimu_fuzzer(trajectory_fuzz)
# apply_config_yaml lives in camimu_pipeline, whose other parts pull in Ceres and every other
# module; config.cpp itself needs only core, yaml-cpp, the gate table (gates.cpp kGateOptions) and the
# number options' table (calibrate_options.cpp: kNumberOptions, kSwitchOptions, kChoiceOptions), so the fuzzer compiles those three files
# (instrumented) instead of linking the whole pipeline library.
camimu_fuzzer(config_fuzz ${PROJECT_SOURCE_DIR}/lib/camimu/pipeline/config.cpp
              ${PROJECT_SOURCE_DIR}/lib/camimu/pipeline/gates.cpp
              ${PROJECT_SOURCE_DIR}/lib/camimu/pipeline/calibrate_options.cpp)
target_include_directories(config_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(config_fuzz PRIVATE yaml-cpp fmt::fmt)
camimu_fuzzer(recording_fuzz)
