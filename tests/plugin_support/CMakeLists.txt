# plugins/common: the helpers the in-tree plugins share (plugin_support::).
primgrasp_add_test(test_ransac SOURCES test_ransac.cpp LIBS pcl_sample_consensus LABELS unit)
target_include_directories(test_ransac PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
