#include "cylinder_rim.h"

PRIMGRASP_PLUGIN(primgrasp::cylinder_rim_descriptor)
