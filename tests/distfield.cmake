# the distance field in the optimiser: a far obstacle, a pending stop signal
microga_script_test(distfield_run distfield_run.sh)
