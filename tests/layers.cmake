# the folders of src/ are layers: no include runs upward, no two modules
# call each other, the README's layout names every module (tests/layers.py;
# skipped with a message where python3 is missing)
find_program(MICROGA_PYTHON3 python3)
if(MICROGA_PYTHON3)
  add_test(NAME layers COMMAND ${MICROGA_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/layers.py ${CMAKE_SOURCE_DIR})
else()
  message(STATUS "python3 not found: the layers test is not registered (scripts/setup-deps --test)")
endif()
