# The third-party headers nearly every unit includes, precompiled once (CAMIMU_PCH): parsing
# Eigen, Ceres, fmt and yaml-cpp took about 1-2 s of each unit's 3-4 s in a clean build
# (docs/performance.md, "Ninth round"). Every target of ours reuses this one and links its usage
# requirements (Ceres's definitions), camimu_pch_flags, in camimu_warnings.
if(CAMIMU_PCH)
  add_library(camimu_pch_flags INTERFACE)
  target_link_libraries(camimu_pch_flags INTERFACE Eigen3::Eigen Ceres::ceres fmt::fmt yaml-cpp)
  add_library(camimu_pch STATIC ${CMAKE_CURRENT_SOURCE_DIR}/precompiled.cpp)
  target_link_libraries(camimu_pch PUBLIC camimu_pch_flags)
  target_precompile_headers(camimu_pch PRIVATE ${CAMIMU_PCH_HEADERS})
  camimu_warnings(camimu_pch)
endif()

# One static library per capability folder under lib/camimu/<module>/.
# camimu_module(NAME DEPS...) globs that folder's .cpp files.
function(camimu_module name)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/camimu/${name}/*.cpp)
  if(_src)
    add_library(camimu_${name} STATIC ${_src})
    target_include_directories(camimu_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
    target_link_libraries(camimu_${name} PUBLIC ${ARGN})
    camimu_warnings(camimu_${name})
  else()
    add_library(camimu_${name} INTERFACE)
    target_include_directories(camimu_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
    target_link_libraries(camimu_${name} INTERFACE ${ARGN})
  endif()
  add_library(camimu::${name} ALIAS camimu_${name})
endfunction()

# Each module links exactly the modules it includes, all of lower layers (tools/check_layers.cmake,
# run by `make test`): 0 core | 1 lie | 2 io, imu, sim | 3 sync, calib | 4 analysis | 5 report |
# 6 pipeline.
camimu_module(core Eigen3::Eigen Threads::Threads OpenSSL::Crypto yaml-cpp fmt::fmt)
camimu_module(lie Eigen3::Eigen)
camimu_module(io camimu::core BZip2::BZip2 SQLite::SQLite3 PkgConfig::LZ4 PkgConfig::ZSTD fmt::fmt)
# The vendored MCAP library (third_party/mcap/README.md), as system headers: no warnings from it.
target_include_directories(camimu_io SYSTEM PRIVATE ${PROJECT_SOURCE_DIR}/third_party/mcap/include)
camimu_module(imu camimu::core camimu::lie)
camimu_module(sync camimu::core camimu::imu camimu::lie fmt::fmt)
camimu_module(sim camimu::core camimu::lie yaml-cpp)
camimu_module(calib camimu::core camimu::imu camimu::lie Ceres::ceres fmt::fmt)
camimu_module(analysis camimu::calib camimu::core camimu::imu camimu::lie fmt::fmt)
camimu_module(report camimu::analysis camimu::core yaml-cpp fmt::fmt)
include(camimu/report/html_assets.cmake)
add_dependencies(camimu_report camimu_report_assets)
camimu_module(pipeline camimu::analysis camimu::calib camimu::core camimu::io camimu::lie camimu::report camimu::sync
  yaml-cpp fmt::fmt)

add_library(camimu_all INTERFACE)
target_link_libraries(camimu_all INTERFACE camimu::pipeline camimu::sim camimu::report
  camimu::analysis camimu::calib camimu::imu camimu::sync camimu::io camimu::lie camimu::core)
add_library(camimu::all ALIAS camimu_all)
