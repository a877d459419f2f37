primgrasp_add_stage(output SOURCES output.cpp read_detection.cpp)  # + pg_stage_io, in the core
