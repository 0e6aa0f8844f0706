file(GLOB _app_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(camimu ${_app_src})
target_link_libraries(camimu PRIVATE camimu::all CLI11::CLI11 fmt::fmt)
camimu_warnings(camimu)
