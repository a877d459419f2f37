# The paper's grasps for a cylinder (Table III), with the side grasp opposite a protrusion.
primgrasp_add_plugin(grasp_strategy cylinder_paper
  SOURCES cylinder_paper.cpp cylinder_grasps.cpp
  ENTRY entry.cpp)
