# the stop rule's error rates on synthetic Bernoulli plans (no simulation)
microga_unit_test(test_stoprule test_stoprule.c)
