# ODE simulation, libccd clearance and microga replay (src/sim.c, src/drive.c,
# src/clearance.c, src/cli_replay.c)
microga_unit_test(test_clearance test_clearance.c)
microga_unit_test(test_sim test_sim.c)
