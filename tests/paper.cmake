# The paper's own worlds: Gazebo's light-only includes and actors, the
# import-gazebo converter, the published solution replayed, and the
# official SDFormat parser agreeing with microga on every shipped world.
microga_script_test(paper_gazebo paper_gazebo.sh)
microga_script_test(paper_solution paper_solution.sh)
