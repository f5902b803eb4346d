# optimiser run and eval end to end through the binary on the shipped worlds
microga_script_test(run_usage run_usage.sh)
microga_script_test(run_determinism run_determinism.sh)
microga_script_test(run_faults run_faults.sh)
microga_script_test(run_eval run_eval.sh)
microga_script_test(run_replay run_replay.sh)
microga_script_test(run_interrupt run_interrupt.sh)
microga_script_test(run_outputs run_outputs.sh)
microga_script_test(run_regression run_regression.sh)
# the optimiser run's own flags: getopt_long rules, limits, stdout failures
microga_script_test(run_options run_options.sh)
# default run folders by definition, no .lock left, a resumed run's total wall time
microga_script_test(run_folders run_folders.sh)
# best.log's bytes of a pinned run: the determinism the docs promise, on the
# platform the pins were recorded on (prints the platform when it differs)
add_test(NAME platform_hash
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/platform_hash.sh $<TARGET_FILE:microga>
                 ${CMAKE_SOURCE_DIR} ${CMAKE_C_COMPILER_ID} ${CMAKE_C_COMPILER_VERSION})
set_tests_properties(platform_hash PROPERTIES ENVIRONMENT "${MICROGA_TEST_ENV}" TIMEOUT 300)
