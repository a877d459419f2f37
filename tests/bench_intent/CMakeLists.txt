# Google Benchmark of one tracker update (docs/intent.md): `build/tests/bench_intent_update`. ctest runs
# it only as a smoke test (one short repetition); timings are read from a manual run.
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: bench_intent_update is not built")
  return()
endif()
add_executable(bench_intent_update bench_intent.cpp)
target_link_libraries(bench_intent_update PRIVATE pg_intent_scorer_distance_orientation_impl
  pg_intent_scorer_goal_inference_impl benchmark::benchmark)
set_target_properties(bench_intent_update PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
add_test(NAME bench_intent_smoke COMMAND bench_intent_update --benchmark_min_time=0)
set_tests_properties(bench_intent_smoke PROPERTIES LABELS "intent;bench")
