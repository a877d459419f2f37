# The superquadric primitive (fit accuracy on one-sided views, degenerate clusters, config) and
# its superquadric_axes grasp strategy.
primgrasp_add_test(test_superquadric SOURCES test_superquadric.cpp
  LIBS pg_primitive_superquadric_impl pg_grasp_strategy_superquadric_axes_impl
  pg_robot_parallel_gripper_impl
  LABELS superquadric unit)
target_include_directories(test_superquadric PRIVATE ${PROJECT_SOURCE_DIR}/plugins)

# Not a test: fit accuracy and time per cluster on one-sided views of known solids, with the
# sphere plugin's fit time as the baseline (the figures in docs/primitives.md, "Superquadric").
add_executable(superquadric_fit_report fit_report.cpp)
target_link_libraries(superquadric_fit_report PRIVATE pg_primitive_superquadric_impl
  pg_primitive_sphere_impl primgrasp_core)
target_include_directories(superquadric_fit_report PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
set_target_properties(superquadric_fit_report PROPERTIES RUNTIME_OUTPUT_DIRECTORY
  ${PROJECT_BINARY_DIR}/bin)

# Through the core: `primitives: [superquadric]` on the demo scene, the modules loaded by name.
primgrasp_add_test(test_superquadric_deployment SOURCES test_deployment.cpp
  LIBS primgrasp_core nlohmann_json::nlohmann_json Eigen3::Eigen LABELS superquadric integration)
add_dependencies(test_superquadric_deployment pg_primitive_superquadric
  pg_grasp_strategy_superquadric_axes pg_robot_parallel_gripper pg_segmenter_euclidean)
