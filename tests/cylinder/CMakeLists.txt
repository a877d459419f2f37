primgrasp_add_test(test_cylinder
  SOURCES test_cylinder.cpp
  LIBS pg_grasp_strategy_sphere_paper_impl pg_grasp_strategy_cylinder_paper_impl
  pg_grasp_strategy_box_paper_impl
  pg_primitive_cylinder_impl pg_robot_parallel_gripper_impl pg::valijson
  LABELS cylinder)
# LoadsAsPlugin loads the module from the build tree.
add_dependencies(test_cylinder pg_primitive_cylinder)
primgrasp_add_test(test_knn_normals
  SOURCES test_knn_normals.cpp
  LIBS pg_primitive_cylinder_impl pg::pcl
  LABELS cylinder)
primgrasp_add_test(test_cylinder_scene
  SOURCES test_cylinder_scene.cpp
  LIBS primgrasp_core nlohmann_json::nlohmann_json Eigen3::Eigen
  LABELS cylinder)
# The Detector loads the primitive and robot modules from the build tree.
add_dependencies(test_cylinder_scene pg_primitive_sphere pg_primitive_cylinder pg_primitive_box
  pg_grasp_strategy_sphere_paper pg_grasp_strategy_cylinder_paper pg_grasp_strategy_box_paper
  pg_robot_parallel_gripper)
# cylinder_residuals.h includes plugins/common (the in-tree plugins' shared helpers).
target_include_directories(test_cylinder PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
