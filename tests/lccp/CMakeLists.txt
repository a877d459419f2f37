# The lccp segmenter's own (PCL-free) steps.
primgrasp_add_test(lccp_test SOURCES lccp_test.cpp LIBS pg_segmenter_lccp_impl LABELS lccp unit)
primgrasp_add_test(lccp_supervoxels_test SOURCES supervoxels_test.cpp
  LIBS pg_segmenter_lccp_impl LABELS lccp unit)
