# An out-of-tree primitive plugin and its grasp strategy built against an installed primgrasp:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build
# gives build/pg_primitive_ellipsoid.so and build/pg_grasp_strategy_ellipsoid_grasps.so (load
# them with PRIMGRASP_PLUGIN_PATH=build) and build/ellipsoid_conformance, the kit run on both.
cmake_minimum_required(VERSION 3.16)
project(primgrasp_ellipsoid VERSION 0.1.0 LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(primgrasp 0.1 REQUIRED)

# The module: file name pg_<kind>_<name>.so, only the entry point visible.
add_library(pg_primitive_ellipsoid MODULE ellipsoid.cpp)
target_link_libraries(pg_primitive_ellipsoid PRIVATE primgrasp::core)
set_target_properties(pg_primitive_ellipsoid PROPERTIES PREFIX ""
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
add_library(pg_grasp_strategy_ellipsoid_grasps MODULE ellipsoid_grasps.cpp)
target_link_libraries(pg_grasp_strategy_ellipsoid_grasps PRIVATE primgrasp::core)
set_target_properties(pg_grasp_strategy_ellipsoid_grasps PROPERTIES PREFIX ""
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Into the same prefix as primgrasp, where the core finds it without PRIMGRASP_PLUGIN_PATH: the
# package's plugin directory relative to its prefix (e.g. lib/x86_64-linux-gnu/primgrasp/plugins).
install(TARGETS pg_primitive_ellipsoid pg_grasp_strategy_ellipsoid_grasps
  LIBRARY DESTINATION ${primgrasp_PLUGIN_INSTALL_DIR})

option(ELLIPSOID_BUILD_TESTS "Build the conformance test" ON)
if(ELLIPSOID_BUILD_TESTS)
  # The kit (primgrasp/testing/conformance.h) is the compiled library primgrasp::conformance,
  # defined by find_package(primgrasp) when GoogleTest is found; it brings GoogleTest along.
  if(NOT TARGET primgrasp::conformance)
    message(FATAL_ERROR "primgrasp::conformance is missing: install GoogleTest (libgtest-dev) "
      "or configure with -DELLIPSOID_BUILD_TESTS=OFF")
  endif()
  add_executable(ellipsoid_conformance conformance_test.cpp)
  target_link_libraries(ellipsoid_conformance PRIVATE primgrasp::conformance)
  enable_testing()
  add_test(NAME ellipsoid_conformance COMMAND ellipsoid_conformance)
  set_tests_properties(ellipsoid_conformance PROPERTIES
    ENVIRONMENT "PRIMGRASP_PLUGIN_PATH=${CMAKE_CURRENT_BINARY_DIR}")
endif()
