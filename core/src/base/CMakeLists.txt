primgrasp_add_stage(base SOURCES error.cpp status.cpp types.cpp interfaces.cpp log.cpp)
