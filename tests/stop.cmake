# Stop signals (base/stop.c): the one blocked set, polling and the one message.
microga_unit_test(test_stop test_stop.c)
