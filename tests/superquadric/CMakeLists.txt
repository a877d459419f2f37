# The superquadric primitive (fit accuracy on one-sided views, degenerate clusters, config) and
# its superquadric_axes grasp strategy.
primgrasp_add_test(test_superquadric SOURCES test_superquadric.cpp
  LIBS pg_primitive_superquadric_impl pg_grasp_strategy_superquadric_axes_impl
  pg_robot_parallel_gripper_impl
  LABELS superquadric unit)
target_include_directories(test_superquadric PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
