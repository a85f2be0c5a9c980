/*
 * suite_main.h - the main() every check program shares: run one suite,
 * exit 0 when every test passed.  Include after <check.h>.
 */
#ifndef CC_SUITE_MAIN_H
#define CC_SUITE_MAIN_H

#include <stdlib.h>

static inline int run_suite(Suite *s)
{
	SRunner *sr = srunner_create(s);
	int failed;

	srunner_run_all(sr, CK_NORMAL);
	failed = srunner_ntests_failed(sr);
	srunner_free(sr);
	return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

#define SUITE_MAIN(make_suite) \
	int main(void) { return run_suite(make_suite()); }

#endif
