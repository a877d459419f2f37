# Point cloud files (PCD, PLY) read without PCL, with every count checked against the file before
# anything is allocated; outputs written whole or not at all; the checked file reading that the
# YAML, JSON and mesh readers share (input_file.h).
primgrasp_add_stage(io SOURCES io.cpp input_file.cpp cloud_fields.cpp pcd.cpp ply.cpp
  output_file.cpp)
