primgrasp_add_plugin(segmenter euclidean
  SOURCES euclidean.cpp
  ENTRY entry.cpp)
