# the folders of src/ are layers: no include runs upward, no two modules call
# each other, and the README names every folder and module (tests/layers.py)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layers COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layers.py ${CMAKE_SOURCE_DIR})
