# Out of memory: every allocation of the world loader, the plan and
# chromosome readers and the checkpoint reader fails in turn (the test's
# own --wrap of malloc, calloc and realloc: tests/fail_alloc.h).
microga_unit_test(test_oom test_oom.c)
target_link_options(test_oom PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
set_tests_properties(test_oom PROPERTIES DISABLED TRUE) # run through oom.sh, with a checkpoint
add_test(NAME oom COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/oom.sh $<TARGET_FILE:microga>
         ${CMAKE_SOURCE_DIR} $<TARGET_FILE:test_oom>)
set_tests_properties(oom PROPERTIES ENVIRONMENT "${MICROGA_TEST_ENV}" TIMEOUT 300)
