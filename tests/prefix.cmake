# Prefix reuse (src/sim/prefix.c, src/sim/snapshot.c, src/sim/prefix_wire.c): one binary,
# four tests. The full check (1,000 maze2 chromosomes and 5 mutants of each)
# is `test_prefix sim 1000`; CTest runs fewer, and fewer again under the
# sanitizers, where a simulation is ~10x slower.
microga_unit_test(test_prefix test_prefix.c)
set_tests_properties(test_prefix PROPERTIES TIMEOUT 60)
if(MICROGA_SANITIZE)
  set(MICROGA_PREFIX_COUNT 10)
else()
  set(MICROGA_PREFIX_COUNT 100)
endif()
foreach(mode sim small pool)
  add_test(NAME test_prefix_${mode} COMMAND test_prefix ${mode} ${MICROGA_PREFIX_COUNT})
  set_tests_properties(test_prefix_${mode} PROPERTIES ENVIRONMENT "${MICROGA_TEST_ENV}" TIMEOUT 300)
endforeach()
