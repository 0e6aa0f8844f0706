include(GoogleTest)
# The tests' precompiled header: the library's (lib/CMakeLists.txt) and GoogleTest's.
if(CAMIMU_PCH)
  add_library(camimu_test_pch STATIC ${PROJECT_SOURCE_DIR}/lib/precompiled.cpp)
  target_link_libraries(camimu_test_pch PUBLIC camimu_pch_flags GTest::gtest)
  target_precompile_headers(camimu_test_pch PRIVATE ${CAMIMU_PCH_HEADERS} <filesystem> <fstream> <random> <sstream>
    <gtest/gtest.h>)
  set(CAMIMU_PCH_FROM camimu_test_pch)
  camimu_warnings(camimu_test_pch)
endif()
# One test executable per lib module: tests/<module>/*_test.cpp -> test_<module>.
# Shared helpers live in tests/support/.
file(GLOB _support CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(camimu_test_support STATIC ${_support} ${CMAKE_CURRENT_SOURCE_DIR}/support/paths.cpp)
target_include_directories(camimu_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(camimu_test_support PUBLIC camimu::core GTest::gtest)
target_compile_definitions(camimu_test_support PRIVATE
  CAMIMU_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CAMIMU_BINARY="$<TARGET_FILE:camimu>")
camimu_warnings(camimu_test_support)

file(GLOB _dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${_dirs})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir} AND NOT dir STREQUAL "support" AND NOT dir STREQUAL "data")
    file(GLOB _tsrc CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
    if(_tsrc)
      add_executable(test_${dir} ${_tsrc})
      target_link_libraries(test_${dir} PRIVATE camimu::all Ceres::ceres)
      # Tests may run the built executable (end-to-end and CLI tests).
      add_dependencies(test_${dir} camimu)
      target_link_libraries(test_${dir} PRIVATE camimu_test_support GTest::gtest_main nlohmann_json::nlohmann_json)
      # Ceres's manifold_test_utils.h needs gmock (Debian libgmock-dev).
      if(TARGET GTest::gmock)
        target_link_libraries(test_${dir} PRIVATE GTest::gmock)
        target_compile_definitions(test_${dir} PRIVATE CAMIMU_HAVE_GMOCK=1)
      endif()
      camimu_warnings(test_${dir})
      # io and ros tests read the recordings RosRecordings.Make writes (below).
      set(_fixtures "")
      if(dir STREQUAL "io" OR dir STREQUAL "ros")
        set(_fixtures FIXTURES_REQUIRED ros_recordings)
      endif()
      gtest_discover_tests(test_${dir} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
        PROPERTIES TIMEOUT 600 ${_fixtures})
    endif()
  endif()
endforeach()

# ROS recordings of the bundled sample by independent writers (rosbags, mcap; pinned, in a venv in
# the build dir, so pip must reach PyPI once): tests/ros/make_recordings.sh. Skipped (77) without
# network; the tests that need the files then skip too, except under CI=true, where they fail.
add_test(NAME RosRecordings.Make
  COMMAND ${PROJECT_SOURCE_DIR}/tests/ros/make_recordings.sh ${CMAKE_BINARY_DIR}/ros_recordings)
set_tests_properties(RosRecordings.Make PROPERTIES FIXTURES_SETUP ros_recordings SKIP_RETURN_CODE 77 TIMEOUT 600)

# The library's layers only point down and lib/CMakeLists.txt links what each module includes.
add_test(NAME Layers.IncludesPointDown
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/tools/check_layers.cmake)

# configs/slurm_array.sh on a one-node Slurm started by the test (docs/batch.md "Slurm"); skipped
# (77) without slurm-wlm/munge or root, except that CI=true makes a start failure a failure.
add_test(NAME Slurm.ArrayRunsEveryJobOnce
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/batch/slurm_array_test.sh $<TARGET_FILE:camimu> ${PROJECT_SOURCE_DIR})
set_tests_properties(Slurm.ArrayRunsEveryJobOnce PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)

# The promise audit (tools/any_rig/promise_audit.py, docs/acceptance.md): 12 phone-like simulated
# recordings with random conditions (seed 2, the seed on which the earlier accelerometer rule gave
# 7 of these 12 a wrong `ok`); fails when any `ok` is more than 4 sigma from the truth.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME PromiseAudit.NoWrongOkOnPhoneLikeSimulations
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/any_rig/promise_audit.py --camimu $<TARGET_FILE:camimu>
      -n 12 --seed 2 --jobs 1 --work ${CMAKE_BINARY_DIR}/promise_audit)
  set_tests_properties(PromiseAudit.NoWrongOkOnPhoneLikeSimulations PROPERTIES TIMEOUT 600)
endif()
