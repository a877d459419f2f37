primgrasp_add_test(box_test SOURCES box_test.cpp
  LIBS pg_grasp_strategy_sphere_paper_impl pg_grasp_strategy_cylinder_paper_impl
  pg_grasp_strategy_box_paper_impl
  pg_primitive_box_impl pg_robot_parallel_gripper_impl LABELS box unit)
target_include_directories(box_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
# The hull against CGAL's: the one test unit that includes CGAL.
primgrasp_add_test(box_hull_test SOURCES hull_test.cpp LIBS pg_primitive_box_impl CGAL::CGAL
  LABELS box unit)
# Through the core: the registry loads the module, the config stage applies its schema.
primgrasp_add_test(box_plugin_test SOURCES box_plugin_test.cpp LIBS primgrasp_core
  LABELS box integration)
add_dependencies(box_plugin_test pg_primitive_box
  pg_grasp_strategy_sphere_paper pg_grasp_strategy_cylinder_paper pg_grasp_strategy_box_paper
  pg_robot_parallel_gripper)

# Not a test: the oriented box against the ground truth and CGAL's box on virtual-sensor views
# (the figures in docs/primitives-box.md).
add_executable(box_obb_report obb_report.cpp)
target_link_libraries(box_obb_report PRIVATE pg_primitive_box_impl primgrasp_core)
target_include_directories(box_obb_report PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
