# The Detector end to end on synthetic frames (no shared data needed).
primgrasp_add_test(test_detector_threads SOURCES test_threads.cpp
  LIBS primgrasp_core nlohmann_json::nlohmann_json Eigen3::Eigen LABELS detector)
add_dependencies(test_detector_threads pg_primitive_sphere pg_primitive_cylinder pg_primitive_box
  pg_grasp_strategy_sphere_paper pg_grasp_strategy_cylinder_paper pg_grasp_strategy_box_paper
  pg_robot_parallel_gripper pg_conformance_broken_throws
  pg_conformance_broken_strategy_none)
target_compile_definitions(test_detector_threads PRIVATE
  PG_BROKEN_DIR="${PROJECT_BINARY_DIR}/tests/conformance_plugins")

# Steady-state heap allocations of a reused Detector: the bench's allocation counter
# replaces malloc and operator new in this executable only -- so not in a sanitizer build, where
# ASan owns malloc (docs/reliability.md).
if(NOT PRIMGRASP_SANITIZE)
  primgrasp_add_test(test_detector_steady_allocations
    SOURCES test_steady_allocations.cpp ${PROJECT_SOURCE_DIR}/tests/bench/alloc_counter.cpp
    LIBS primgrasp_core nlohmann_json::nlohmann_json Eigen3::Eigen LABELS detector)
  add_dependencies(test_detector_steady_allocations pg_primitive_sphere pg_primitive_cylinder
    pg_primitive_box
  pg_grasp_strategy_sphere_paper pg_grasp_strategy_cylinder_paper pg_grasp_strategy_box_paper
  pg_robot_parallel_gripper)
endif()

# The detector's scheduler on its own (internal header).
primgrasp_add_test(test_task_queue SOURCES test_task_queue.cpp LABELS detector unit)
target_include_directories(test_task_queue PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
find_package(Threads REQUIRED)
target_link_libraries(test_task_queue PRIVATE Threads::Threads)

# The log handler and the detector's info lines (primgrasp/log.h).
primgrasp_add_test(test_log SOURCES test_log.cpp LIBS primgrasp_core pg::pcl LABELS detector)
add_dependencies(test_log pg_primitive_sphere pg_primitive_cylinder pg_primitive_box
  pg_grasp_strategy_sphere_paper pg_grasp_strategy_cylinder_paper pg_grasp_strategy_box_paper
  pg_robot_parallel_gripper)

# Per-call frame options (Detector::detect with FrameOptions).
primgrasp_add_test(test_detector_frame_options SOURCES test_frame_options.cpp
  LIBS primgrasp_core nlohmann_json::nlohmann_json Eigen3::Eigen LABELS detector)
add_dependencies(test_detector_frame_options pg_primitive_sphere pg_primitive_cylinder
  pg_primitive_box
  pg_grasp_strategy_sphere_paper pg_grasp_strategy_cylinder_paper pg_grasp_strategy_box_paper
  pg_robot_parallel_gripper pg_segmenter_euclidean)
