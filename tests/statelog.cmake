# State log writer and reader (src/sim/statelog.c)
microga_unit_test(test_statelog test_statelog.c)
