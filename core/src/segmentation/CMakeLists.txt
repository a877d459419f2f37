# The other scene stages are not link dependencies here: primgrasp_core whole-archives every
# stage, and a plain dependency would clash with that. Tests link the stages they need.
primgrasp_add_stage(segmentation SOURCES segmentation.cpp pcl_console.cpp DEPS pg::pcl)
