primgrasp_add_stage(detector SOURCES detector.cpp detection_log.cpp provenance.cpp)
