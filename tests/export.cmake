# Export module: calibration tables, plan export formats, the export command
# and the robot programs it writes (run against stand-ins of the robot
# libraries in tests/arsdk_stub/ and tests/data/export/node-stub/).
microga_unit_test(test_export_calibration test_export_calibration.c)
microga_unit_test(test_export test_export.c)
microga_script_test(export_cli export_cli.sh)
microga_script_test(export_arsdk export_arsdk.sh)
microga_script_test(export_node export_node.sh)
set_tests_properties(export_node PROPERTIES SKIP_RETURN_CODE 77)
microga_script_test(export_replay export_replay.sh)
microga_unit_test(test_export_sim test_export_sim.c)
microga_script_test(export_run export_run.sh)
# the exported program's timing against the simulated plan (one robot model)
microga_script_test(export_sim_time export_sim_time.sh)
microga_script_test(export_names export_names.sh)
# the ROS 2 program against the stand-in rclpy (tests/data/export/rclpy-stub)
microga_script_test(export_ros2 export_ros2.sh)
