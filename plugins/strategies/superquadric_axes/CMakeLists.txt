# Grasps of a superquadric along its axes (docs/primitives.md, "Superquadric"): header-only
# geometry (plugins/common/superquadric_geometry.h), no Ceres.
primgrasp_add_plugin(grasp_strategy superquadric_axes
  SOURCES superquadric_axes.cpp
  ENTRY entry.cpp)
