primgrasp_add_plugin(intent_scorer distance_orientation
  SOURCES distance_orientation.cpp
  ENTRY entry.cpp)
