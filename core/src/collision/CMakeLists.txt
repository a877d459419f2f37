# The grasps' collision check against the scene and the grasp order (docs/frames.md): Eigen only.
primgrasp_add_stage(collision SOURCES collision.cpp)
