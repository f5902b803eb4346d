# Each module's tests live in tests/<module>.cmake, included here in name order.
# Helpers for those files:
#   microga_unit_test(NAME SOURCES...)   a C test linked against the core library
#   microga_script_test(NAME SCRIPT)     a bash script run as `bash SCRIPT MICROGA_BINARY SOURCE_DIR`
set(MICROGA_TEST_ENV
  "MICROGA_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
  "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:suppressions=${CMAKE_SOURCE_DIR}/tests/asan.supp"
  "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/lsan.supp"
  "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")

function(microga_unit_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE microga_core)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${MICROGA_TEST_ENV}" TIMEOUT 300)
endfunction()

function(microga_script_test name script)
  add_test(NAME ${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:microga> ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${MICROGA_TEST_ENV}" TIMEOUT 300)
endfunction()

file(GLOB MICROGA_TEST_FRAGMENTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT MICROGA_TEST_FRAGMENTS)
foreach(fragment ${MICROGA_TEST_FRAGMENTS})
  include(${fragment})
endforeach()
