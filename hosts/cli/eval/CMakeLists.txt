# `primgrasp eval ...` (docs/eval.md): a static library so that tests/eval links the same code.
find_package(Threads REQUIRED)
add_library(pg_eval STATIC
  catalogue.cpp catalogue_run.cpp grasp_error.cpp scenes.cpp svg.cpp report.cpp)
target_include_directories(pg_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_link_libraries(pg_eval PUBLIC primgrasp_core pg_stage_config pg_stage_io Threads::Threads
  PRIVATE pg_viewer)
# No source-tree path goes into the binary: the catalogue is found relative to the executable,
# at DATADIR/primgrasp/eval/ (eval.h), in the install and in the build tree alike.
file(RELATIVE_PATH pg_data_relative ${CMAKE_INSTALL_FULL_BINDIR}
  ${CMAKE_INSTALL_FULL_DATADIR}/primgrasp)
target_compile_definitions(pg_eval PRIVATE PRIMGRASP_EVAL_DATA_RELATIVE="${pg_data_relative}")
configure_file(catalogue.yaml ${PRIMGRASP_DATA_OUTPUT_DIR}/eval/catalogue.yaml COPYONLY)
install(FILES catalogue.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/primgrasp/eval)
