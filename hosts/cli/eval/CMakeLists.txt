# `primgrasp eval ...` (docs/eval.md): a static library so that tests/eval links the same code.
find_package(Threads REQUIRED)
add_library(pg_eval STATIC
  catalogue.cpp catalogue_run.cpp grasp_error.cpp scenes.cpp svg.cpp report.cpp)
target_include_directories(pg_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_link_libraries(pg_eval PUBLIC primgrasp_core pg_stage_config Threads::Threads PRIVATE pg::pcl)
target_compile_definitions(pg_eval PRIVATE
  PRIMGRASP_EVAL_CATALOGUE="${CMAKE_CURRENT_SOURCE_DIR}/catalogue.yaml"
  PRIMGRASP_EVAL_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  PRIMGRASP_EVAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
