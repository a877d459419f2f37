// The C entry point of pg_grasp_strategy_superquadric_axes.so.
#include "superquadric_axes.h"

PRIMGRASP_PLUGIN(primgrasp::superquadric_axes_descriptor)
