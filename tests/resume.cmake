# checkpoints and --resume: the module's unit test, and each algorithm
# interrupted and resumed end to end (run_resume.sh ALGORITHM)
microga_unit_test(test_checkpoint test_checkpoint.c)
foreach(alg paper microga robust)
  add_test(NAME run_resume_${alg}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_resume.sh $<TARGET_FILE:microga>
                   ${CMAKE_SOURCE_DIR} ${alg})
  set_tests_properties(run_resume_${alg} PROPERTIES ENVIRONMENT "${MICROGA_TEST_ENV}" TIMEOUT 300)
endforeach()
# output integrity: mgAtomicFile under a full disk, and the binary with an
# unwritable or full --out
microga_unit_test(test_atomic test_atomic.c)
microga_script_test(run_outfull run_outfull.sh)
# hand-edited checkpoints: the checksum and the invariants behind it
microga_script_test(resume_edits resume_edits.sh)
