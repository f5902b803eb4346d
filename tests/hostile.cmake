# Hostile and careless use of the command line: planted symlinks at the
# atomic writers' names, FIFOs and devices as input files, signals while
# eval waits, two runs into one directory, invalid UTF-8 into eval's JSON,
# plans whose total motion would run for hours, a goal 900 m away, closed
# or full standard streams, a full TMPDIR and ulimit -f, outputs naming
# their own inputs.
microga_script_test(atomic_cli atomic_cli.sh)
microga_script_test(input_types input_types.sh)
microga_script_test(eval_signals eval_signals.sh)
microga_script_test(eval_json_fuzz eval_json_fuzz.sh)
microga_script_test(plan_limits plan_limits.sh)
microga_script_test(run_lock run_lock.sh)
# the run directory's lock: refused while held, its file removed by unlock
microga_unit_test(test_rundir_lock test_rundir_lock.c)
microga_script_test(setup_far_goal setup_far_goal.sh)
microga_script_test(standard_streams standard_streams.sh)
microga_script_test(scratch_full scratch_full.sh)
microga_script_test(outputs_not_inputs outputs_not_inputs.sh)
