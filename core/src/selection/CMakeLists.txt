# No PCL: the surface variation's neighbours come from primgrasp/point_grid.h and its voxel
# reduction is voxel_grid_centroids (PCL VoxelGrid's output, checked against it in
# tests/selection); boost's integer_sort is header-only.
primgrasp_add_stage(selection SOURCES selection.cpp DEPS Boost::headers)
