/* The public header compiles as C++ (extern "C") and as strict C11, and the
   library compiles as one translation unit through INFLATABLE_IMPLEMENTATION. */
#include "../harness.h"
#include "../../inflatable.h"

static int run(const char *cmd) {
    int rc = system(cmd);
    if (rc != 0) fprintf(stderr, "    command failed (%d): %s\n", rc, cmd);
    return rc;
}

static void test_header_compiles_as_cxx(void) {
    CHECK(run("printf '#include \"inflatable.h\"\\nint main(){infl_ctx *c=nullptr; (void)infl_ctx_create(&c,nullptr); infl_ctx_destroy(c); return 0;}\\n' "
              "| ${CXX:-c++} -std=c++11 -Wall -Wextra -Werror -I. -x c++ -fsyntax-only -") == 0);
}

static void test_header_compiles_as_strict_c(void) {
    CHECK(run("printf '#include \"inflatable.h\"\\nint main(void){return 0;}\\n' "
              "| ${CC:-cc} -std=c11 -Wall -Wextra -Wpedantic -Werror -I. -x c -fsyntax-only -") == 0);
}

static void test_single_translation_unit(void) {
    CHECK(run("${CC:-cc} -std=c11 -O0 -D_POSIX_C_SOURCE=200809L -I. -c inflatable_impl/library.c "
              "-o build/test-tmp/library_single_tu.o") == 0);
}

int main(int argc, char **argv) {
    static const infl_test tests[] = {
        TEST(test_header_compiles_as_cxx), TEST(test_header_compiles_as_strict_c),
        TEST(test_single_translation_unit),
    };
    return infl_test_main(argc, argv, tests, TEST_COUNT(tests));
}
