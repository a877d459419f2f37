# The core library: public API in include/primgrasp/, one folder per pipeline stage in src/.
add_library(primgrasp_core SHARED)
add_library(primgrasp::core ALIAS primgrasp_core)
include(GenerateExportHeader)
generate_export_header(primgrasp_core BASE_NAME PRIMGRASP
  EXPORT_FILE_NAME ${PROJECT_BINARY_DIR}/core/include/primgrasp/export.h)
configure_file(include/primgrasp/version.h.in ${PROJECT_BINARY_DIR}/core/include/primgrasp/version.h
  @ONLY)

# Stages, in pipeline order. A stage folder joins the build once it has its CMakeLists.txt.
set(PRIMGRASP_STAGE_DIRS
  base        # value types, status, the plugin interfaces' out-of-line destructors
  io          # PCD/PLY loading and writing
  config      # YAML deployment config, schemas, defaults
  registry    # plugin search path and loading (Boost.DLL)
  frame       # camera -> base transform
  support_plane
  clustering
  filtering   # radius outlier removal, MLS smoothing
  segmentation  # the scene stages chained: input cloud -> object clusters
  selection   # surface variation and Delta (Sec. IV-A)
  collision   # the grasps' hand volume against the scene, the grasp order
  detector    # the whole pipeline
  output      # detection JSON
  intent      # shared control: intent tracker and scorer loading (docs/intent.md)
  synth       # the virtual sensor
)
foreach(stage IN LISTS PRIMGRASP_STAGE_DIRS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${stage}/CMakeLists.txt)
    add_subdirectory(src/${stage})
  endif()
endforeach()

get_property(stages GLOBAL PROPERTY PRIMGRASP_STAGES)
target_sources(primgrasp_core PRIVATE src/base/library.cpp)
target_link_libraries(primgrasp_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${stages}>")
target_include_directories(primgrasp_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/core/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(primgrasp_core PROPERTIES VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR} EXPORT_NAME core)

# ---- install (conformance kit helper) ---------------------------------------------------------
# The core library, its public headers (with the conformance kit under primgrasp/testing/) and
# the generated export.h; the targets join the primgraspTargets export set (see the top level).
install(TARGETS primgrasp_core EXPORT primgraspTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/primgrasp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/core/include/primgrasp/export.h
  ${PROJECT_BINARY_DIR}/core/include/primgrasp/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/primgrasp)

# The conformance kit's compiled checks (needs GoogleTest; docs/writing-plugins.md).
if(TARGET GTest::gtest)
  add_subdirectory(testing)
endif()
