primgrasp_add_plugin(primitive cylinder
  SOURCES cylinder.cpp cylinder_fit.cpp knn_normals.cpp protrusion.cpp
  ENTRY entry.cpp
  DEPS pg::pcl Ceres::ceres)
