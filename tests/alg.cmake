# improved micro-GA: geodesic distance field and the algorithm's operators
microga_unit_test(test_distfield test_distfield.c)
microga_unit_test(test_ga_improved test_ga_improved.c)
microga_script_test(alg_maze2 alg_maze2.sh)
microga_script_test(alg_default alg_default.sh)
