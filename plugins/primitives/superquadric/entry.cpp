// The C entry point of pg_primitive_superquadric.so.
#include "superquadric.h"

PRIMGRASP_PLUGIN(primgrasp::superquadric_descriptor)
