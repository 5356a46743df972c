/* Compiles the library into this translation unit (the stb way). */
#define INFLATABLE_IMPLEMENTATION
#include "../inflatable.h"
