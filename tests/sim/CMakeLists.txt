# The grasp simulation (hosts/sim, MuJoCo): a smoke test of one grasp, the failure causes, the
# `primgrasp eval execute` command.
primgrasp_add_test(test_sim SOURCES test_sim.cpp LIBS pg_sim LABELS sim)
add_dependencies(test_sim primgrasp primgrasp_sim pg_primitive_sphere pg_primitive_cylinder
  pg_primitive_box pg_robot_parallel_gripper pg_robot_mico)
