primgrasp_add_plugin(intent_scorer goal_inference
  SOURCES goal_inference.cpp
  ENTRY entry.cpp)
