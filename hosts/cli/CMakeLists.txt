add_subdirectory(intent)  # `primgrasp intent` (pg_cli_intent)
add_executable(primgrasp main.cpp commands.cpp)
target_link_libraries(primgrasp PRIVATE primgrasp_core CLI11::CLI11 pg_cli_intent)
install(TARGETS primgrasp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
