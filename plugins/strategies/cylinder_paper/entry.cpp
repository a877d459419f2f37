#include "cylinder_paper.h"

PRIMGRASP_PLUGIN(primgrasp::cylinder_paper_descriptor)
