# plans of more than six moves: a --moves 12 run replayed, exported in
# every format and resumed
microga_script_test(moves_long moves_long.sh)
