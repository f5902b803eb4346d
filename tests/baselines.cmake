# baselines and the comparison harness (bench/baselines/), short mode;
# skipped with a message where Debian's python3-deap is missing
microga_script_test(baselines baselines.sh)
set_tests_properties(baselines PROPERTIES SKIP_RETURN_CODE 77)
# the OMPL peer (bench/baselines/ompl.sh), short mode; skipped where
# Debian's libompl-dev is missing
microga_script_test(ompl_peer ompl_peer.sh)
set_tests_properties(ompl_peer PROPERTIES SKIP_RETURN_CODE 77)
