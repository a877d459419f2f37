// The C entry point of pg_intent_scorer_distance_orientation.so.
#include "distance_orientation.h"

PRIMGRASP_PLUGIN(primgrasp::distance_orientation_descriptor)
