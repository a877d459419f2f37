# The Detector end to end on synthetic frames (no shared data needed).
primgrasp_add_test(test_detector_threads SOURCES test_threads.cpp
  LIBS primgrasp_core nlohmann_json::nlohmann_json Eigen3::Eigen LABELS detector)
add_dependencies(test_detector_threads pg_primitive_sphere pg_primitive_cylinder pg_primitive_box
  pg_robot_parallel_gripper)

# Steady-state heap allocations of a reused Detector (issue 7): the bench's allocation counter
# replaces malloc and operator new in this executable only.
primgrasp_add_test(test_detector_steady_allocations
  SOURCES test_steady_allocations.cpp ${PROJECT_SOURCE_DIR}/tests/bench/alloc_counter.cpp
  LIBS primgrasp_core nlohmann_json::nlohmann_json Eigen3::Eigen LABELS detector)
add_dependencies(test_detector_steady_allocations pg_primitive_sphere pg_primitive_cylinder
  pg_primitive_box pg_robot_parallel_gripper)
