#include "cylinder_handle.h"

PRIMGRASP_PLUGIN(primgrasp::cylinder_handle_descriptor)
