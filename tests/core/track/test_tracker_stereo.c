#include "ad_test.h"
int main(void) { AD_CHECK(1); return ad_test_finish(); }
