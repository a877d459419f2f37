# Each plugin in its own folder: plugins/primitives/<name>/, plugins/robots/<name>/,
# plugins/intent/<name>/ (intent scorers), plugins/segmenters/<name>/, plugins/strategies/<name>/
# (grasp strategies).
file(GLOB plugin_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/primitives/*
     ${CMAKE_CURRENT_SOURCE_DIR}/robots/* ${CMAKE_CURRENT_SOURCE_DIR}/intent/*
     ${CMAKE_CURRENT_SOURCE_DIR}/segmenters/* ${CMAKE_CURRENT_SOURCE_DIR}/strategies/*)
list(SORT plugin_dirs)
foreach(dir IN LISTS plugin_dirs)
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
