# The benchmark's in-process program (bench/bench.sh builds it by name; it is
# not part of the default build or of the test suite).
add_executable(mgbench mgbench.c)
target_include_directories(mgbench PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(mgbench PRIVATE microga_core)

# bench/distfield.sh: the distance field's build on one world
add_executable(distfield_bench distfield.c)
target_link_libraries(distfield_bench PRIVATE microga_core)

# the stop rule off line: its exact rates, and its decisions on recorded outcomes
add_executable(stoprule_bench stoprule.c)
target_link_libraries(stoprule_bench PRIVATE microga_core)

# the moves' choice's time, without and with the kinematic spread
add_executable(legs_bench legs.c)
target_link_libraries(legs_bench PRIVATE microga_core)
