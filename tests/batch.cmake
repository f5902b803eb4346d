# microga batch: the serial batch end to end, and interrupted and resumed; in a -DMICROGA_MPI=ON build
# also the batch over 3 MPI ranks against the serial one (skipped, exit 77,
# where mpirun is missing)
microga_script_test(batch_serial batch.sh)
microga_script_test(batch_resume batch_resume.sh)
if(MICROGA_MPI)
  microga_script_test(batch_mpi batch_mpi.sh)
  set_tests_properties(batch_mpi PROPERTIES SKIP_RETURN_CODE 77)
endif()
# docs/batch.md's CI recipe, its two code blocks run as the page writes them
# (20 short nominal runs, about 40 CPU seconds)
microga_script_test(docs_ci_recipe docs_ci_recipe.sh)
set_tests_properties(docs_ci_recipe PROPERTIES TIMEOUT 900)
