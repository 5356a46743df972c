/* patterns — every file of the module (one translation unit per module). */
#include "patterns.h"
