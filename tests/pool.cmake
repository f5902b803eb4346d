# forked evaluation pool: ordering, jobs independence, fault injection, clean-up
microga_unit_test(test_pool test_pool.c)
microga_unit_test(test_pool_batch test_pool_batch.c)
microga_unit_test(test_pool_stop test_pool_stop.c)
