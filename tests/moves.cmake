# plans of more than six moves: a --moves 12 run replayed, exported in
# every format and resumed; the distance field's shortest way as a plan
microga_script_test(moves_long moves_long.sh)
microga_unit_test(test_ga_route test_ga_route.c)
