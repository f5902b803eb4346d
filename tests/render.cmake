# Render module: pictures of worlds and trajectories (OSMesa -> PNG), the
# `microga render` command, and the convergence plot script.
microga_unit_test(test_render test_render.c)

microga_script_test(render_plot render_plot.sh)
set_tests_properties(render_plot PROPERTIES SKIP_RETURN_CODE 77)
microga_unit_test(test_render_maze2 test_render_maze2.c)
microga_unit_test(test_render_sim test_render_sim.c)
microga_script_test(render_cli render_cli.sh)
microga_unit_test(test_render_lazy test_render_lazy.c)
microga_script_test(render_missing_osmesa render_missing_osmesa.sh)
# walls in a big maze's map stand out from the 1 m grid lines they lie on
microga_unit_test(test_render_walls test_render_walls.c)
