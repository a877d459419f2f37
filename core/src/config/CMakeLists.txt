# YAML deployment config. The schemas/*.json texts are embedded into the library, so that an
# installed binary does not depend on the source tree.
file(GLOB pg_schema_files CONFIGURE_DEPENDS ${PRIMGRASP_SCHEMA_DIR}/*.json)
list(SORT pg_schema_files)
set(PG_SCHEMA_ENTRIES "")
foreach(schema IN LISTS pg_schema_files)
  get_filename_component(schema_name ${schema} NAME)
  file(READ ${schema} schema_text)
  string(APPEND PG_SCHEMA_ENTRIES
    "      {\"${schema_name}\", R\"pg_schema(${schema_text})pg_schema\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${schema})
endforeach()
configure_file(embedded_schemas.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_schemas.cpp @ONLY)

primgrasp_add_stage(config
  SOURCES config.cpp yaml_schema.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_schemas.cpp
  DEPS yaml-cpp pg::valijson)  # + pg_stage_io (input_file.h), linked whole into the core
# GCC 12 reports -Wdangling-pointer inside yaml-cpp 0.7's inlined Node accessors (iterating a
# map's key/value proxies); the pointer is to the iterator's own node, not a dead temporary.
set_source_files_properties(yaml_schema.cpp PROPERTIES
  COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-dangling-pointer>)

# Gripper files that robot plugins ship (plugins/robots/*/grippers/*.yaml; `robot: NAME` in the
# config, docs/robots.md): copied beside the plugin directory, in the build tree and installed,
# where load_config() looks for them.
file(GLOB pg_gripper_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/plugins/robots/*/grippers/*.yaml)
foreach(gripper IN LISTS pg_gripper_files)
  get_filename_component(gripper_name ${gripper} NAME)
  configure_file(${gripper} ${PROJECT_BINARY_DIR}/lib/primgrasp/grippers/${gripper_name} COPYONLY)
endforeach()
install(FILES ${pg_gripper_files} DESTINATION ${CMAKE_INSTALL_LIBDIR}/primgrasp/grippers)
