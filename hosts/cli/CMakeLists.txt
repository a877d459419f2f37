# stdout written with its errors seen (standard_output.h), for every command.
add_library(pg_cli_output STATIC standard_output.cpp)
target_include_directories(pg_cli_output PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pg_cli_output PUBLIC primgrasp_core)

add_subdirectory(heap)    # the heap policy of `detect` (pg_cli_heap)
add_subdirectory(intent)  # `primgrasp intent` (pg_cli_intent)
add_subdirectory(eval)    # `primgrasp eval` (pg_eval)
add_executable(primgrasp main.cpp commands.cpp detect_command.cpp view_command.cpp
  eval/eval_command.cpp)
target_link_libraries(primgrasp PRIVATE primgrasp_core CLI11::CLI11 pg_cli_intent pg_eval
  pg_cli_output pg_viewer pg_cli_heap)
install(TARGETS primgrasp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The built-in demo scene, for `primgrasp synth PREFIX/share/primgrasp/demo/scene.yaml`.
install(FILES demo/scene.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/primgrasp/demo)
# The build tree's data directory (eval.h, default_data_dir) is the shared data beside the
# source tree; an install has none until the user provides one.
if(EXISTS ${PROJECT_SOURCE_DIR}/../shared/data AND NOT EXISTS ${PRIMGRASP_DATA_OUTPUT_DIR}/data)
  file(MAKE_DIRECTORY ${PRIMGRASP_DATA_OUTPUT_DIR})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/../shared/data ${PRIMGRASP_DATA_OUTPUT_DIR}/data SYMBOLIC)
endif()
