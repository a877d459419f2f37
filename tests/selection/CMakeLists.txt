primgrasp_add_test(test_selection SOURCES test_selection.cpp
  LIBS pg_stage_selection pg_stage_base pcl_surface pcl_kdtree pcl_filters LABELS selection)
target_include_directories(test_selection PRIVATE ${PROJECT_SOURCE_DIR}/core/src)

# Not a test: prints Delta of the paper's objects for the N given on the command line
# (the figures in docs/primitives.md).
add_executable(selection_delta_report delta_report.cpp)
target_link_libraries(selection_delta_report PRIVATE pg_stage_selection pg_stage_base pcl_surface)
target_include_directories(selection_delta_report PRIVATE ${PROJECT_SOURCE_DIR}/tests/common
  ${PROJECT_SOURCE_DIR}/core/src)

# The selection's real-data targets, end to end through the Detector (skips without ../shared/data).
primgrasp_add_test(test_selection_real SOURCES test_selection_real.cpp
  LIBS primgrasp_core nlohmann_json::nlohmann_json Eigen3::Eigen LABELS selection)
add_dependencies(test_selection_real pg_primitive_sphere pg_primitive_cylinder pg_primitive_box
  pg_grasp_strategy_sphere_paper pg_grasp_strategy_cylinder_paper pg_grasp_strategy_box_paper
  pg_robot_parallel_gripper)

# Not a test: per-point dump of one cluster's fits (diagnosis of the fit comparison).
add_executable(selection_cluster_dump cluster_dump.cpp)
target_link_libraries(selection_cluster_dump PRIVATE primgrasp_core pg_stage_segmentation
  pg_stage_support_plane pg_stage_frame pg_stage_clustering pg_stage_filtering pg_stage_io)
target_include_directories(selection_cluster_dump PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
