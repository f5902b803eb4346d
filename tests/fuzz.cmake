# Fuzzing regressions and hostile input (tests/fuzz/).
#
# fuzz_replay_<target>: the libFuzzer harness of each reader linked with a
# plain main() (tests/fuzz/fuzz_replay.c) that feeds it every seed corpus
# input and every kept crash input, so found bugs stay fixed in the normal
# gcc build without clang. The fuzzing itself is scripts/fuzz.
foreach(target world chromosome plan calibration statelog eval checkpoint)
  microga_unit_test(fuzz_replay_${target} fuzz/fuzz_${target}.c fuzz/fuzz_replay.c)
  target_include_directories(fuzz_replay_${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
  target_compile_definitions(fuzz_replay_${target} PRIVATE
    FUZZ_REPLAY_DIRS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${target}:${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/${target}")
endforeach()

# hostile world files against the real binary: external entities, entity
# expansion, a 100 MB file, 100k nested elements (time and memory measured)
microga_script_test(fuzz_hostile fuzz/hostile.sh)

# valgrind's leak check on a short real run (skipped without valgrind, and
# in sanitizer builds, where ASan already checks leaks and valgrind cannot run)
microga_script_test(fuzz_valgrind fuzz/valgrind.sh)
set_tests_properties(fuzz_valgrind PROPERTIES SKIP_RETURN_CODE 77)
if(MICROGA_SANITIZE)
  set_property(TEST fuzz_valgrind fuzz_hostile APPEND PROPERTY ENVIRONMENT "MICROGA_SANITIZED=1")
endif()
