# The grasp simulation (hosts/sim, MuJoCo): a smoke test of one grasp, the failure causes, the
# `primgrasp eval execute` command.
primgrasp_add_test(test_sim SOURCES test_sim.cpp LIBS pg_sim LABELS sim)
# The hand-clearance test uses the strategies' arithmetic, plugins/common/support_clearance.h.
target_include_directories(test_sim PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
add_dependencies(test_sim primgrasp primgrasp_sim pg_primitive_sphere pg_primitive_cylinder
  pg_primitive_box
  pg_grasp_strategy_sphere_paper pg_grasp_strategy_cylinder_paper pg_grasp_strategy_box_paper
  pg_robot_parallel_gripper pg_robot_mico)
# The detection side never loads MuJoCo: neither the primgrasp command nor the core links it.
add_test(NAME sim.primgrasp_does_not_link_mujoco
  COMMAND sh -c "ldd '$<TARGET_FILE:primgrasp>' '$<TARGET_FILE:primgrasp_core>' | grep -q mujoco && exit 1 || exit 0")
set_tests_properties(sim.primgrasp_does_not_link_mujoco PROPERTIES LABELS sim)
# The strategies beyond the paper (cylinder_handle, cylinder_rim) executed on rendered mugs and
# cups: their grasps through the same execution path as the paper's.
primgrasp_add_test(test_sim_strategies SOURCES test_sim_strategies.cpp LIBS pg_sim LABELS sim)
add_dependencies(test_sim_strategies pg_primitive_sphere pg_primitive_cylinder pg_primitive_box
  pg_grasp_strategy_sphere_paper pg_grasp_strategy_cylinder_paper pg_grasp_strategy_box_paper
  pg_grasp_strategy_cylinder_handle pg_grasp_strategy_cylinder_rim pg_robot_mico
  pg_segmenter_euclidean)
# The superquadric deployment executed on rendered ellipsoids.
primgrasp_add_test(test_sim_superquadric SOURCES test_sim_superquadric.cpp LIBS pg_sim
  LABELS sim)
add_dependencies(test_sim_superquadric pg_primitive_superquadric
  pg_grasp_strategy_superquadric_axes pg_robot_mico pg_segmenter_euclidean)
