/* End to end on the saddle (design_end_to_end.h). */
#include "design_end_to_end.h"

static void test_design_end_to_end_saddle(void) { design_e2e_run(1); }

static const infl_test TESTS[] = {
    TEST(test_design_end_to_end_saddle),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
