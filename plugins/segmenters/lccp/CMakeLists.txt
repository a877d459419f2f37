# PCL's LCCP stays in lccp.cpp: the plugin's only translation unit with PCL.
primgrasp_add_plugin(segmenter lccp
  SOURCES lccp.cpp merge.cpp crease.cpp neighbourhood.cpp supervoxels.cpp
  ENTRY entry.cpp
  DEPS pg::pcl)
