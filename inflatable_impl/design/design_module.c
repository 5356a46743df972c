/* design — every file of the module (one translation unit per module). */
#include "design.h"
