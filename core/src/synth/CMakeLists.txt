# The virtual sensor: ray-cast 2.5D clouds of analytic scenes and triangle meshes (docs/synth.md).
primgrasp_add_stage(synth
  SOURCES synth.cpp scene.cpp raycast.cpp mesh_obj.cpp mesh_cgal.cpp
  DEPS yaml-cpp CGAL::CGAL)  # + pg_stage_config and pg_stage_io, linked whole into the core (tests link it)
# CGAL's optimal bounding box needs its Eigen support; mesh_cgal.cpp is the only CGAL unit.
set_source_files_properties(mesh_cgal.cpp PROPERTIES COMPILE_DEFINITIONS CGAL_EIGEN3_ENABLED)
