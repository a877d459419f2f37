primgrasp_add_test(test_sphere SOURCES test_sphere.cpp
  LIBS pg_primitive_sphere_impl pg_robot_parallel_gripper_impl LABELS sphere)
target_include_directories(test_sphere PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
