# The paper's grasps for a box (Table IV): on the fitted faces along +-v1 and +Z.
primgrasp_add_plugin(grasp_strategy box_paper
  SOURCES box_paper.cpp box_grasps.cpp
  ENTRY entry.cpp)
