# the improved micro-GA (--algorithm microga, the default): its operators,
# the distance field's route its first population holds, and its golden
# pins on maze2
microga_unit_test(test_ga_improved test_ga_improved.c)
microga_unit_test(test_ga_route test_ga_route.c)
microga_script_test(alg_maze2 alg_maze2.sh)
microga_script_test(alg_default alg_default.sh)
