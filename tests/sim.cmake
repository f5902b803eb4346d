# ODE simulation, libccd clearance and microga replay (src/sim/sim.c, src/sim/drive.c,
# src/sim/clearance.c, src/cli/cli_replay.c)
microga_unit_test(test_clearance test_clearance.c)
microga_unit_test(test_sim test_sim.c)
microga_unit_test(test_sim_shapes test_sim_shapes.c)
microga_unit_test(test_sim_physics test_sim_physics.c)

# random maze2 plans: one binary, two tests (they run in parallel under ctest -j)
add_executable(test_sim_maze test_sim_maze.c)
target_include_directories(test_sim_maze PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(test_sim_maze PRIVATE microga_core)
if(MICROGA_SANITIZE)
  # replay mode (whole plans, a record every step, libccd on each) is ~10x
  # slower under the sanitizers: 12 plans instead of 60 keep CI short
  target_compile_definitions(test_sim_maze PRIVATE MG_TEST_REPLAY_PLANS=12)
endif()
foreach(mode optimiser replay)
  add_test(NAME test_sim_maze_${mode} COMMAND test_sim_maze ${mode})
  set_tests_properties(test_sim_maze_${mode} PROPERTIES ENVIRONMENT "${MICROGA_TEST_ENV}" TIMEOUT 300)
endforeach()
microga_script_test(replay_cli replay_cli.sh)
microga_script_test(sim_index sim_index.sh)
