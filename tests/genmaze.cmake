# scripts/gen-maze: move counts, determinism, worlds that load; skipped
# with a message where python3 is missing
microga_script_test(gen_maze gen_maze.sh)
set_tests_properties(gen_maze PROPERTIES SKIP_RETURN_CODE 77)
