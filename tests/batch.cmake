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
# names with line breaks, quotes and backquotes reach gnuplot (batch's
# convergence.png, scripts/plot-convergence) as data, never as commands
microga_script_test(gnuplot_names gnuplot_names.sh)
set_tests_properties(gnuplot_names PROPERTIES SKIP_RETURN_CODE 77)
# batch.csv's world column and batch.md's tables with hostile world names
microga_script_test(batch_names batch_names.sh)
# what a batch keeps: the build id, every file a world loads, resolved defaults
microga_script_test(batch_keep batch_keep.sh)
# --expect-reach at its limits, an unreadable --expect, a held OUT, BOMs
microga_script_test(batch_checks batch_checks.sh)
microga_script_test(batch_suspend batch_suspend.sh)
# convergence.png draws runs that stopped in their first generation
microga_script_test(batch_png batch_png.sh)
set_tests_properties(batch_png PROPERTIES SKIP_RETURN_CODE 77)
