microga_unit_test(test_spread test_spread.c)
