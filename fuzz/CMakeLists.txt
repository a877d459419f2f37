# libFuzzer targets, one per parser (docs/reliability.md). Configured with -DPRIMGRASP_FUZZ=ON
# (clang), which also instruments every library for coverage and builds it with ASan + UBSan;
# `make fuzz` builds them (target `fuzz`), makes the seed corpora and runs each for a while.
add_custom_target(fuzz)

# pg_fuzz_target(NAME LIBS ...): fuzz/fuzz_NAME.cpp -> build-fuzz/fuzz/fuzz_NAME
function(pg_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/core/src
    ${PROJECT_SOURCE_DIR}/plugins)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_dependencies(fuzz fuzz_${name})
endfunction()

set(pg_fuzz_plugins pg_primitive_sphere_impl pg_primitive_cylinder_impl pg_primitive_box_impl
  pg_grasp_strategy_sphere_paper_impl pg_grasp_strategy_cylinder_paper_impl
  pg_grasp_strategy_box_paper_impl pg_robot_parallel_gripper_impl pg_robot_mico_impl
  pg_segmenter_euclidean_impl)
set(pg_fuzz_scorers pg_intent_scorer_goal_inference_impl pg_intent_scorer_distance_orientation_impl)

pg_fuzz_target(pcd LIBS pg_stage_io)
pg_fuzz_target(ply LIBS pg_stage_io)
pg_fuzz_target(config LIBS primgrasp_core ${pg_fuzz_plugins})
pg_fuzz_target(scene LIBS pg_stage_synth pg_stage_config pg_stage_io pg_stage_base)
pg_fuzz_target(detection LIBS pg_stage_output pg_stage_io pg_stage_base)
pg_fuzz_target(trajectory LIBS pg_cli_intent ${pg_fuzz_scorers})
pg_fuzz_target(plugin_descriptor LIBS primgrasp_core pg_robot_parallel_gripper_impl
  pg_primitive_sphere_impl pg_grasp_strategy_sphere_paper_impl pg_segmenter_euclidean_impl)
