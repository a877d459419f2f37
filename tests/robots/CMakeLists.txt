primgrasp_add_test(test_robots
  SOURCES test_robots.cpp
  LIBS pg_grasp_strategy_cylinder_paper_impl pg_robot_mico_impl pg_robot_parallel_gripper_impl
  pg_primitive_cylinder_impl yaml-cpp
  LABELS robots)
# Loads the robot and primitive modules and the gripper files from the build tree.
add_dependencies(test_robots pg_robot_mico pg_robot_parallel_gripper pg_primitive_sphere
  pg_primitive_cylinder pg_primitive_box
  pg_grasp_strategy_sphere_paper pg_grasp_strategy_cylinder_paper pg_grasp_strategy_box_paper)
