#include "sphere_paper.h"

PRIMGRASP_PLUGIN(primgrasp::sphere_paper_descriptor)
