# The box-like primitive by plane decomposition (paper Sec. IV-B-3, Table IV).
# Links the two PCL modules it uses rather than pg::pcl: PCL_LIBRARIES drags in all of VTK,
# whose Debian package needs MPI::MPI_C, which nothing has found (generation fails).
primgrasp_add_plugin(primitive box
  SOURCES box.cpp plane_decomposition.cpp oriented_box.cpp
  ENTRY entry.cpp
  DEPS ${PCL_SAMPLE_CONSENSUS_LIBRARIES} ${PCL_COMMON_LIBRARIES} CGAL::CGAL)
# CGAL's optimal bounding box needs its Eigen support; only oriented_box.cpp includes CGAL.
set_source_files_properties(oriented_box.cpp PROPERTIES COMPILE_DEFINITIONS CGAL_EIGEN3_ENABLED)
