# Shared control (`primgrasp intent`, docs/intent.md): a static library so that tests link it.
add_library(pg_cli_intent STATIC intent_cli.cpp intent_command.cpp simulate_command.cpp
  simulation.cpp trajectory.cpp)
target_include_directories(pg_cli_intent PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(pg_cli_intent PUBLIC primgrasp_core pg_cli_output PRIVATE CLI11::CLI11)
