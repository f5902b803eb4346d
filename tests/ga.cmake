# micro-GA, RNG and fitness cache unit tests (synthetic fitness, no ODE)
microga_unit_test(test_rng test_rng.c)
microga_unit_test(test_ga test_ga.c)
microga_unit_test(test_fitness test_fitness.c)
