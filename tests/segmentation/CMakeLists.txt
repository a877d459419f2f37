primgrasp_add_test(test_segmentation SOURCES test_segmentation.cpp
  LIBS pg_stage_segmentation pg_stage_support_plane pg_stage_frame pg_stage_clustering
       pg_stage_filtering pg_stage_io pg_stage_base LABELS segmentation)
# The internal API (core/src/segmentation/segmentation.h and the stage headers).
target_include_directories(test_segmentation PRIVATE ${PROJECT_SOURCE_DIR}/core/src
  ${PROJECT_SOURCE_DIR}/plugins/segmenters/euclidean)

# MLS accuracy on synthetic Kinect-like views (stock mode against pcl::MovingLeastSquares).
primgrasp_add_test(test_smoothing SOURCES test_smoothing.cpp
  LIBS pg_stage_filtering pg_stage_base pg::pcl LABELS segmentation)
target_include_directories(test_smoothing PRIVATE ${PROJECT_SOURCE_DIR}/core/src)

# primgrasp/euclidean_components.h against pcl::EuclideanClusterExtraction.
primgrasp_add_test(test_euclidean_components SOURCES test_euclidean_components.cpp
  LIBS primgrasp_core pg::pcl LABELS segmentation)

# Clouds cropped to a workspace box: the support plane of a narrow table patch.
primgrasp_add_test(test_cropped SOURCES test_cropped.cpp LIBS primgrasp_core LABELS segmentation)
add_dependencies(test_cropped pg_primitive_sphere pg_primitive_cylinder pg_primitive_box
  pg_grasp_strategy_sphere_paper pg_grasp_strategy_cylinder_paper pg_grasp_strategy_box_paper
  pg_robot_parallel_gripper pg_segmenter_euclidean pg_segmenter_lccp)
