# A grasp across the handle of a cylinder with a protrusion (a mug), beyond Table III.
primgrasp_add_plugin(grasp_strategy cylinder_handle
  SOURCES cylinder_handle.cpp
  ENTRY entry.cpp)
