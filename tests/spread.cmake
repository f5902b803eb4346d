microga_unit_test(test_spread test_spread.c)
microga_script_test(robust_run robust_run.sh)
