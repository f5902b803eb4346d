# The paper's own worlds: Gazebo's light-only includes and actors, the
# import-gazebo converter, the published solution replayed, and the
# official SDFormat parser agreeing with microga on every shipped world.
microga_script_test(paper_gazebo paper_gazebo.sh)
microga_script_test(paper_solution paper_solution.sh)
microga_script_test(import_gazebo import_gazebo.sh)
set_tests_properties(import_gazebo PROPERTIES SKIP_RETURN_CODE 77)

# the SDFormat check: C++ and libsdformat only here, so microga itself
# never needs either
find_package(sdformat12 QUIET)
if(sdformat12_FOUND)
  enable_language(CXX)
  add_executable(check_sdf sdformat/check_sdf.cc)
  set_target_properties(check_sdf PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  target_link_libraries(check_sdf PRIVATE sdformat12::sdformat12)
  # it checks the world files and microga's JSON, not its own memory: under
  # the sanitizers libsdformat's parsing alone took a minute a file
  target_compile_options(check_sdf PRIVATE -fno-sanitize=all)
  target_link_options(check_sdf PRIVATE -fno-sanitize=all)
  add_test(NAME sdformat
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sdformat/sdformat.sh $<TARGET_FILE:microga>
                   ${CMAKE_SOURCE_DIR} $<TARGET_FILE:check_sdf>)
  set_tests_properties(sdformat PROPERTIES ENVIRONMENT "${MICROGA_TEST_ENV}" TIMEOUT 600)
else()
  message(STATUS "sdformat12 not found: the SDFormat test is not built")
endif()
