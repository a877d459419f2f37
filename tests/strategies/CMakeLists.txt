# The grasp_strategy kind through the detector: the config's per-type lists, their order, the
# names in the output, and the refusal of two strategies that make the same group.
primgrasp_add_test(test_strategies SOURCES test_strategies.cpp
  LIBS primgrasp_core nlohmann_json::nlohmann_json Eigen3::Eigen LABELS strategies unit)
add_dependencies(test_strategies pg_primitive_sphere pg_primitive_cylinder pg_primitive_box
  pg_grasp_strategy_sphere_paper pg_grasp_strategy_cylinder_paper pg_grasp_strategy_box_paper
  pg_robot_parallel_gripper pg_segmenter_euclidean)
# The strategies beyond the paper (cylinder_handle, cylinder_rim) on synthetic mugs and cups
# fitted by the cylinder plugin, with the conformance kit's strategy checks.
primgrasp_add_test(test_handle_and_rim SOURCES test_handle_and_rim.cpp
  LIBS pg_grasp_strategy_cylinder_handle_impl pg_grasp_strategy_cylinder_rim_impl
  pg_primitive_cylinder_impl pg_robot_parallel_gripper_impl primgrasp_conformance
  LABELS strategies unit)
