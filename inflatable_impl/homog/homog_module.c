/* homog — every file of the module (one translation unit per module). */
#include "homog.h"
