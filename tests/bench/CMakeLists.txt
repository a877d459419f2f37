# The benchmark harness (docs/performance.md): Google Benchmark, not a unit test.
# build/bin/primgrasp_bench; `make bench` runs it and writes docs/performance.md.
if(NOT benchmark_FOUND)
  message(STATUS "primgrasp_bench: Google Benchmark (libbenchmark-dev) not found, not built")
  return()
endif()
# Its allocation counter replaces malloc, which ASan must own (docs/reliability.md).
if(PRIMGRASP_SANITIZE)
  message(STATUS "primgrasp_bench: not built in a sanitizer build")
  return()
endif()

add_executable(primgrasp_bench
  main.cpp
  scenes.cpp
  alloc_counter.cpp
  bench_pipeline.cpp
  bench_stages.cpp
  reference_pipeline.cpp
  process.cpp
  report.cpp
  report_process.cpp)
# The public API through the shared core (Detector, io, synth, output, plugins), plus the
# internal stage functions for the per-stage benchmarks: those are hidden in the shared core,
# so the bench links its own copy of the stage archives it calls.
target_link_libraries(primgrasp_bench PRIVATE
  primgrasp_core
  pg_stage_segmentation pg_stage_support_plane pg_stage_frame pg_stage_clustering
  pg_stage_filtering pg_stage_selection
  pg::pcl benchmark::benchmark)
# The CLI's heap policy, for the first-frame figures with and without it.
if(TARGET pg_cli_heap)
  target_link_libraries(primgrasp_bench PRIVATE pg_cli_heap)
  target_compile_definitions(primgrasp_bench PRIVATE PRIMGRASP_BENCH_HEAP_POLICY=1)
endif()
target_include_directories(primgrasp_bench PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_compile_definitions(primgrasp_bench PRIVATE
  PRIMGRASP_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
set_target_properties(primgrasp_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# The detector loads the primitive and robot modules from the build tree.
get_property(pg_bench_plugins GLOBAL PROPERTY PRIMGRASP_PLUGINS)
add_dependencies(primgrasp_bench ${pg_bench_plugins})
# The start-up and batch figures run the CLI from beside the bench binary.
if(TARGET primgrasp)
  add_dependencies(primgrasp_bench primgrasp)
endif()

# Smoke test so the harness cannot rot: a tiny filter, one iteration each, no assertion on time.
# It fails when the binary crashes, a benchmark reports an error, or the summary is not printed.
add_test(NAME bench_smoke COMMAND primgrasp_bench
  "--benchmark_filter=^(e2e/primgrasp/synth_1obj|stage/frame/synth_1obj|e2e/reference_voxel/synth_1obj)/"
  --bench-smoke)
set_tests_properties(bench_smoke PROPERTIES LABELS bench TIMEOUT 120
  PASS_REGULAR_EXPRESSION "bench summary: [1-9][0-9]* benchmarks, 0 errors"
  FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
