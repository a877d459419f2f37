add_subdirectory(eval)
add_executable(primgrasp main.cpp commands.cpp eval/eval_command.cpp)
target_link_libraries(primgrasp PRIVATE primgrasp_core CLI11::CLI11 pg_eval)
install(TARGETS primgrasp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
