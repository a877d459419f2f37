# The plugins that the hostile_input tests' runs of the CLI load. A plugin is loaded by name only:
# these are the default config's primitives, their grasp strategies, segmenter and robot, and both
# scorers of `intent`;
# no such test names the lccp segmenter or the mico robot, so the sanitizer subset for CI
# (`hostile_input_tests`, below) does not build them.
set(pg_hostile_input_plugins pg_primitive_sphere pg_primitive_cylinder pg_primitive_box
  pg_grasp_strategy_sphere_paper pg_grasp_strategy_cylinder_paper pg_grasp_strategy_box_paper
  pg_segmenter_euclidean pg_robot_parallel_gripper pg_intent_scorer_goal_inference
  pg_intent_scorer_distance_orientation)

# Tests live next to what they test: tests/<stage or plugin>/. Each folder joins when it has a
# CMakeLists.txt.
file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT test_dirs)
foreach(dir IN LISTS test_dirs)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The sanitizer build's subset for CI (`make test-asan-ci`, docs/reliability.md): the CLI, the
# plugins that its runs load, and the tests labelled hostile_input -- the bad-input matrix and
# the parsers' tests (pg_hostile_input_plugins, above).
get_property(pg_hostile_input_tests GLOBAL PROPERTY PRIMGRASP_HOSTILE_INPUT_TESTS)
add_custom_target(hostile_input_tests)
add_dependencies(hostile_input_tests primgrasp ${pg_hostile_input_plugins}
  ${pg_hostile_input_tests})
