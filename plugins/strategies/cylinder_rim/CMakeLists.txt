# A pinch on the rim of an open cup or glass whose inner wall is seen, beyond Table III.
primgrasp_add_plugin(grasp_strategy cylinder_rim
  SOURCES cylinder_rim.cpp
  ENTRY entry.cpp)
