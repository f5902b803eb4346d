# microga batch: the serial batch end to end, and interrupted and resumed; in a -DMICROGA_MPI=ON build
# also the batch over 3 MPI ranks against the serial one (skipped, exit 77,
# where mpirun is missing)
microga_script_test(batch_serial batch.sh)
microga_script_test(batch_resume batch_resume.sh)
if(MICROGA_MPI)
  microga_script_test(batch_mpi batch_mpi.sh)
  set_tests_properties(batch_mpi PROPERTIES SKIP_RETURN_CODE 77)
endif()
microga_script_test(batch_suspend batch_suspend.sh)
