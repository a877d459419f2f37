# The grasps' collision check and grasp order (core/src/collision) on hand-made scenes, and the
# detector's collision results on a rendered one.
primgrasp_add_test(test_collision SOURCES test_collision.cpp
  LIBS pg_stage_collision pg_robot_parallel_gripper_impl primgrasp_core LABELS collision)
target_include_directories(test_collision PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
add_dependencies(test_collision pg_primitive_sphere pg_primitive_cylinder pg_primitive_box
  pg_grasp_strategy_sphere_paper pg_grasp_strategy_cylinder_paper pg_grasp_strategy_box_paper
  pg_robot_parallel_gripper)
