# the geodesic distance field: the module on its own, then in the optimiser
# (a far obstacle, a pending stop signal)
microga_unit_test(test_distfield test_distfield.c)
microga_script_test(distfield_run distfield_run.sh)
