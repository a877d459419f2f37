# The heap policy of the hosts that detect (heap.h): the CLI, and the bench's first-frame figures.
add_library(pg_cli_heap STATIC heap.cpp)
target_include_directories(pg_cli_heap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
