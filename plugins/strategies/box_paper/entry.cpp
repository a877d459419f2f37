#include "box_paper.h"

PRIMGRASP_PLUGIN(primgrasp::box_paper_descriptor)
