# World loader tests: unit tests on inline XML and tests/data/world, and the
# `microga world` command on the shipped worlds and on hostile files.
microga_unit_test(test_world test_world.c)
target_compile_definitions(test_world PRIVATE MICROGA_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data/world")
microga_unit_test(test_world_errors test_world_errors.c)
target_compile_definitions(test_world_errors PRIVATE MICROGA_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data/world")
microga_script_test(world_cli world_cli.sh)
microga_script_test(world_check world_check.sh)
microga_script_test(world_many world_many.sh)
microga_unit_test(test_world_cancel test_world_cancel.c)
microga_script_test(setup_signals setup_signals.sh)
# Gazebo diff-drive robots: welded fixed joints, ball casters, sensors, the
# drive plugin spellings, the shipped burger_class / pioneer_class, --robot
microga_unit_test(test_robots test_robots.c)
target_compile_definitions(test_robots PRIVATE MICROGA_WORLDS="${CMAKE_SOURCE_DIR}/worlds")
microga_script_test(robots_cli robots_cli.sh)
