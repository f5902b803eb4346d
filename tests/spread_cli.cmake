# The robot's spread on the command line and in pictures: replay --spread
# (src/cli/cli_replay.c), the calibration's spread lines, the spread picture.
microga_unit_test(test_render_spread test_render_spread.c)
microga_script_test(replay_spread replay_spread.sh)
microga_unit_test(test_spread_export test_spread_export.c)
microga_script_test(replay_spread_stop replay_spread_stop.sh)
