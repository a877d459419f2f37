// The C entry point of pg_segmenter_euclidean.so.
#include "euclidean.h"

PRIMGRASP_PLUGIN(primgrasp::euclidean_segmenter_descriptor)
