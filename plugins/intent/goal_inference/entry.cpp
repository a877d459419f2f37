// The C entry point of pg_intent_scorer_goal_inference.so.
#include "goal_inference.h"

PRIMGRASP_PLUGIN(primgrasp::goal_inference_descriptor)
