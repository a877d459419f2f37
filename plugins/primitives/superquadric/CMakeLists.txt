# The superquadric primitive (docs/primitives.md, "Superquadric"): a bounded Ceres solve.
# Ceres stays in superquadric_fit.cpp; the public header names none of it.
primgrasp_add_plugin(primitive superquadric
  SOURCES superquadric.cpp superquadric_fit.cpp
  ENTRY entry.cpp
  DEPS Ceres::ceres)
