/* core — every file of the module (one translation unit per module). */
#include "ctx.c"
#include "thread_pool.c"
#include "numbers.c"
#include "text_buffer.c"
#include "files.c"
#include "clock_random.c"
