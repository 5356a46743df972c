/* sim — every file of the module (one translation unit per module). */
#include "sim.h"
