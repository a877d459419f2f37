# Every third-party dependency, from Debian's packages (cmake/debian-packages.txt).
# Each becomes one target named pg::<dep> so that the rest of the build links targets.

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Debian's VTK 9.1 (pulled in by PCL's config) names MPI::MPI_C in the link interface of
# VTK::mpi without finding MPI; nothing here uses MPI, so an empty stand-in lets CMake generate.
if(NOT TARGET MPI::MPI_C)
  add_library(MPI::MPI_C INTERFACE IMPORTED)
endif()

# PCL: only the modules the pipeline uses; its variables are wrapped in one interface target.
find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search sample_consensus segmentation
             filters features surface)
# The component targets, not ${PCL_LIBRARIES}: the latter drags in VTK, whose VTK::mpi target
# fails CMake's generate step on Debian 12 (MPI::MPI_C not found), and none of it is needed.
add_library(pg_pcl INTERFACE)
target_include_directories(pg_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_link_libraries(pg_pcl INTERFACE pcl_common pcl_io pcl_kdtree pcl_search
  pcl_sample_consensus pcl_segmentation pcl_filters pcl_features pcl_surface)
target_compile_definitions(pg_pcl INTERFACE ${PCL_DEFINITIONS})
add_library(pg::pcl ALIAS pg_pcl)

find_package(Ceres 2.1 REQUIRED)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)

# valijson is header-only and ships no CMake package on Debian.
find_path(VALIJSON_INCLUDE_DIR valijson/validator.hpp REQUIRED)
add_library(pg_valijson INTERFACE)
target_include_directories(pg_valijson SYSTEM INTERFACE ${VALIJSON_INCLUDE_DIR})
add_library(pg::valijson ALIAS pg_valijson)

# GoogleTest: the tests, and the conformance kit's library (core/testing), which is built and
# installed whenever GoogleTest is there.
if(PRIMGRASP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(benchmark QUIET)
else()
  find_package(GTest QUIET)
endif()
