find_package(benchmark REQUIRED)
file(GLOB _bench_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
add_executable(camimu_bench ${_bench_src})
# One file at a time: the benchmarks are built rarely, and their file-local names overlap.
set_target_properties(camimu_bench PROPERTIES UNITY_BUILD OFF)
target_link_libraries(camimu_bench PRIVATE camimu::all benchmark::benchmark benchmark::benchmark_main)
# cost_bench times the analytic costs against the tests' AutoDiff twins (tests/calib/autodiff_twins.hpp).
target_include_directories(camimu_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
camimu_warnings(camimu_bench)
target_include_directories(camimu_bench SYSTEM PRIVATE ${PROJECT_SOURCE_DIR}/third_party/mcap/include)
