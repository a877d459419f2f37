# The conformance kit (primgrasp/testing/conformance.h), compiled: a static library that holds
# every check and the GoogleTest registration, so that a plugin's test includes neither valijson
# nor the checks' templates. Installed (export set primgraspConformanceTargets) as
# primgrasp::conformance when GoogleTest is present.
add_library(primgrasp_conformance STATIC conformance.cpp intent_conformance.cpp
  segmenter_conformance.cpp)
add_library(primgrasp::conformance ALIAS primgrasp_conformance)
target_link_libraries(primgrasp_conformance PUBLIC primgrasp_core GTest::gtest Threads::Threads)
# valijson is header-only: its include directory, not its target, so the export names no
# build-only target.
target_include_directories(primgrasp_conformance SYSTEM PRIVATE ${VALIJSON_INCLUDE_DIR})
set_target_properties(primgrasp_conformance PROPERTIES EXPORT_NAME conformance)
install(TARGETS primgrasp_conformance EXPORT primgraspConformanceTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT primgraspConformanceTargets NAMESPACE primgrasp::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/primgrasp)
