# plans of more than six moves: a --moves 12 run replayed, exported in
# every format and resumed
microga_script_test(moves_long moves_long.sh)
# a plan with too few moves for the way says how many the way needs
microga_script_test(moves_hint moves_hint.sh)
set_tests_properties(moves_hint PROPERTIES SKIP_RETURN_CODE 77)
