primgrasp_add_test(test_synth SOURCES test_synth.cpp
  LIBS pg_stage_synth pg_stage_config pg_stage_io pg_stage_base LABELS synth)
# Mesh objects and household shapes; reads the internal mesh API (core/src/synth/mesh.h) to
# check points against the placed mesh, and the YCB scans of ../shared/data (skips without them).
primgrasp_add_test(test_synth_mesh SOURCES test_synth_mesh.cpp
  LIBS pg_stage_synth pg_stage_config pg_stage_io pg_stage_base LABELS synth)
target_include_directories(test_synth_mesh PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
