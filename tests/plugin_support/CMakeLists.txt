# plugins/common: the helpers the in-tree plugins share (plugin_support::).
primgrasp_add_test(test_ransac SOURCES test_ransac.cpp LIBS pcl_sample_consensus LABELS unit)
target_include_directories(test_ransac PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
primgrasp_add_test(test_support_clearance SOURCES test_support_clearance.cpp
  LIBS pg_robot_parallel_gripper_impl LABELS unit)
target_include_directories(test_support_clearance PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
