# The conformance kit (core/include/primgrasp/testing/) on every in-tree plugin, and on
# deliberately broken modules to show that each check catches what it is for.
set(pg_broken_dir ${PROJECT_BINARY_DIR}/tests/conformance_plugins)
set(pg_broken_targets)
# Each variant a primitive; those that break a grasp rule (and the control) also as a grasp
# strategy (BROKEN_STRATEGY_MODULE), the variants that break only the fit grasped by the
# control's strategy, which serves them all.
set(pg_fit_variants nondeterministic throws bad_defaults stale_inliers)
set(pg_grasp_variants none nan_pose non_orthonormal left_handed far_grasps omega silent
    made_and_missing undeclared_label)
foreach(variant ${pg_grasp_variants} ${pg_fit_variants})
  string(TOUPPER ${variant} upper)
  set(target pg_conformance_broken_${variant})
  add_library(${target} MODULE broken/broken_primitive.cpp)
  target_compile_definitions(${target} PRIVATE BROKEN_${upper} BROKEN_NAME="broken_${variant}")
  target_link_libraries(${target} PRIVATE primgrasp_core)
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME pg_primitive_broken_${variant}
    LIBRARY_OUTPUT_DIRECTORY ${pg_broken_dir})
  list(APPEND pg_broken_targets ${target})
endforeach()
foreach(variant ${pg_grasp_variants})
  string(TOUPPER ${variant} upper)
  set(serves broken_${variant})
  if(variant STREQUAL "none")
    foreach(fit_variant ${pg_fit_variants})
      string(APPEND serves " broken_${fit_variant}")
    endforeach()
  endif()
  set(target pg_conformance_broken_strategy_${variant})
  add_library(${target} MODULE broken/broken_primitive.cpp)
  target_compile_definitions(${target} PRIVATE BROKEN_${upper} BROKEN_NAME="broken_${variant}"
    BROKEN_SERVES="${serves}" BROKEN_STRATEGY_MODULE)
  target_link_libraries(${target} PRIVATE primgrasp_core)
  set_target_properties(${target} PROPERTIES PREFIX ""
    OUTPUT_NAME pg_grasp_strategy_broken_${variant} LIBRARY_OUTPUT_DIRECTORY ${pg_broken_dir})
  list(APPEND pg_broken_targets ${target})
endforeach()

# Broken segmenters (broken/broken_segmenter.cpp), pg_segmenter_broken_<variant>.so.
foreach(variant none throws not_candidate twice merges nondeterministic)
  string(TOUPPER ${variant} upper)
  set(target pg_conformance_broken_segmenter_${variant})
  add_library(${target} MODULE broken/broken_segmenter.cpp)
  target_compile_definitions(${target} PRIVATE BROKEN_${upper} BROKEN_NAME="broken_${variant}")
  target_link_libraries(${target} PRIVATE primgrasp_core)
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME pg_segmenter_broken_${variant}
    LIBRARY_OUTPUT_DIRECTORY ${pg_broken_dir})
  list(APPEND pg_broken_segmenters ${target})
endforeach()

set(pg_real_plugins pg_primitive_sphere pg_primitive_cylinder pg_primitive_box pg_robot_mico
  pg_robot_parallel_gripper
  pg_grasp_strategy_sphere_paper pg_grasp_strategy_cylinder_paper pg_grasp_strategy_box_paper
  pg_grasp_strategy_cylinder_handle pg_grasp_strategy_cylinder_rim pg_primitive_superquadric
  pg_grasp_strategy_superquadric_axes)

primgrasp_add_test(test_conformance SOURCES test_conformance.cpp
  LIBS primgrasp_conformance yaml-cpp LABELS conformance)
target_compile_definitions(test_conformance PRIVATE
  PG_CONFORMANCE_YAML="${CMAKE_CURRENT_SOURCE_DIR}/plugins.yaml")
add_dependencies(test_conformance ${pg_real_plugins})

primgrasp_add_test(test_kit_catches SOURCES test_kit_catches.cpp
  LIBS primgrasp_conformance LABELS conformance)
target_compile_definitions(test_kit_catches PRIVATE PG_BROKEN_DIR="${pg_broken_dir}")
add_dependencies(test_kit_catches pg_robot_parallel_gripper ${pg_broken_targets})

# The segmenter kit on the in-tree segmenters and on the broken ones; the detector's checks of a
# segmenter's output.
primgrasp_add_test(test_segmenter_kit SOURCES test_segmenter_kit.cpp
  LIBS primgrasp_conformance pg_segmenter_euclidean_impl pg_segmenter_lccp_impl LABELS conformance)
target_compile_definitions(test_segmenter_kit PRIVATE PG_BROKEN_DIR="${pg_broken_dir}")
add_dependencies(test_segmenter_kit pg_segmenter_euclidean pg_segmenter_lccp
  pg_primitive_sphere pg_primitive_cylinder pg_primitive_box
  pg_grasp_strategy_sphere_paper pg_grasp_strategy_cylinder_paper pg_grasp_strategy_box_paper
  pg_robot_parallel_gripper
  ${pg_broken_segmenters})

# ---- out of tree: install, build docs/examples/ellipsoid against the prefix, run it ----------
# Needs the whole project built (cmake --install installs every target).
set(pg_oot ${PROJECT_BINARY_DIR}/tests/out_of_tree)
set(pg_oot_src ${PROJECT_SOURCE_DIR}/docs/examples/ellipsoid)
add_test(NAME out_of_tree.install
  COMMAND ${CMAKE_COMMAND} -E env --unset=DESTDIR
          ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${pg_oot}/prefix)
# A sanitizer build's library needs the consumer built with the same runtime.
set(pg_oot_flags)
if(PRIMGRASP_SANITIZE)
  foreach(kind EXE SHARED MODULE)
    list(APPEND pg_oot_flags "-DCMAKE_${kind}_LINKER_FLAGS=-fsanitize=address,undefined")
  endforeach()
  list(APPEND pg_oot_flags "-DCMAKE_CXX_FLAGS=${PRIMGRASP_SANITIZER_CXX_FLAGS}")
endif()
add_test(NAME out_of_tree.configure
  COMMAND ${CMAKE_COMMAND} -S ${pg_oot_src} -B ${pg_oot}/build -DCMAKE_BUILD_TYPE=Release
          -DCMAKE_PREFIX_PATH=${pg_oot}/prefix ${pg_oot_flags})
add_test(NAME out_of_tree.build COMMAND ${CMAKE_COMMAND} --build ${pg_oot}/build -j2)
add_test(NAME out_of_tree.conformance COMMAND ${pg_oot}/build/ellipsoid_conformance)
add_test(NAME out_of_tree.detect
  COMMAND ${CMAKE_COMMAND} -DPREFIX=${pg_oot}/prefix -DWORK=${pg_oot}/detect
          -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree -P ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree/detect.cmake)
set_tests_properties(out_of_tree.install PROPERTIES FIXTURES_SETUP pg_oot_prefix
  LABELS "conformance;out_of_tree")
set_tests_properties(out_of_tree.configure PROPERTIES FIXTURES_REQUIRED pg_oot_prefix
  FIXTURES_SETUP pg_oot_configured LABELS "conformance;out_of_tree")
set_tests_properties(out_of_tree.build PROPERTIES
  FIXTURES_REQUIRED "pg_oot_prefix;pg_oot_configured" FIXTURES_SETUP pg_oot_built
  LABELS "conformance;out_of_tree")
set_tests_properties(out_of_tree.conformance out_of_tree.detect PROPERTIES
  FIXTURES_REQUIRED "pg_oot_prefix;pg_oot_built" LABELS "conformance;out_of_tree"
  ENVIRONMENT "PRIMGRASP_PLUGIN_PATH=${pg_oot}/build")
