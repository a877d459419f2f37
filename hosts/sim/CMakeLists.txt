# The grasp simulation (docs/execution.md): MuJoCo (Debian's libmujoco-dev, its CMake package
# mujoco::mujoco) is linked here only -- never by primgrasp_core or the `primgrasp` command,
# which runs `primgrasp_sim` from beside itself for `eval execute|execution`.
find_package(mujoco REQUIRED CONFIG)
add_library(pg_sim STATIC scene_model.cpp mjcf.cpp simulator.cpp execute.cpp)
target_include_directories(pg_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pg_sim PUBLIC primgrasp_core pg_eval PRIVATE mujoco::mujoco yaml-cpp)
# The mass table is a data file of the install (share/primgrasp/sim), found relative to the
# executable like the evaluation catalogue.
configure_file(masses.yaml ${PRIMGRASP_DATA_OUTPUT_DIR}/sim/masses.yaml COPYONLY)
install(FILES masses.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/primgrasp/sim)

add_executable(primgrasp_sim main.cpp execute_command.cpp benchmark.cpp benchmark_report.cpp)
target_link_libraries(primgrasp_sim PRIVATE pg_sim CLI11::CLI11 yaml-cpp)
install(TARGETS primgrasp_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
