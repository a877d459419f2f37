// The C entry point of pg_segmenter_lccp.so.
#include "lccp.h"

PRIMGRASP_PLUGIN(primgrasp::lccp_segmenter_descriptor)
