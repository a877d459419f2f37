primgrasp_add_test(test_eval SOURCES test_eval.cpp LIBS pg_eval LABELS eval)
# The detector loads the plugins from the build tree's plugin directory.
add_dependencies(test_eval pg_primitive_sphere pg_primitive_cylinder pg_primitive_box
  pg_grasp_strategy_sphere_paper pg_grasp_strategy_cylinder_paper pg_grasp_strategy_box_paper
  pg_robot_parallel_gripper)
