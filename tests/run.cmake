# optimiser run and eval end to end through the binary on the shipped worlds
microga_script_test(run_usage run_usage.sh)
microga_script_test(run_determinism run_determinism.sh)
microga_script_test(run_faults run_faults.sh)
microga_script_test(run_eval run_eval.sh)
microga_script_test(run_replay run_replay.sh)
microga_script_test(run_interrupt run_interrupt.sh)
microga_script_test(run_outputs run_outputs.sh)
microga_script_test(run_regression run_regression.sh)
# the optimiser run's own flags: getopt_long rules, limits, stdout failures
microga_script_test(run_options run_options.sh)
# default run folders by definition, no .lock left, a resumed run's total wall time
microga_script_test(run_folders run_folders.sh)
