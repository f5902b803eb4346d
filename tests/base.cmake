# Base services: the stop signals (base/stop.c: the one blocked set, polling,
# the one message) and the monotonic clock (base/common.c).
microga_unit_test(test_stop test_stop.c)
microga_unit_test(test_clock test_clock.c)
