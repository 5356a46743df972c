/* fab — every file of the module (one translation unit per module). */
#include "fab.h"
