# The paper's grasps for a sphere (Table II): header-only geometry, no PCL.
primgrasp_add_plugin(grasp_strategy sphere_paper
  SOURCES sphere_paper.cpp
  ENTRY entry.cpp)
