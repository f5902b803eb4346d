# the robust search's policy (start, confirmation, stop rule, re-test,
# answer) and the scored race, driven by a fake sampler: no simulation
microga_unit_test(test_robust_policy test_robust_policy.c)
