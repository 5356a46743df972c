/* End to end on the dome (design_end_to_end.h). */
#include "design_end_to_end.h"

static void test_design_end_to_end_dome(void) { design_e2e_run(0); }

static const infl_test TESTS[] = {
    TEST(test_design_end_to_end_dome),
};
int main(int argc, char **argv) { return infl_test_main(argc, argv, TESTS, TEST_COUNT(TESTS)); }
