# improved micro-GA: geodesic distance field and the algorithm's operators
microga_unit_test(test_distfield test_distfield.c)
