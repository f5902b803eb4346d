cmake_minimum_required(VERSION 3.18)
project(microga VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(MICROGA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MICROGA_TESTS "Build the test suite" ON)
option(MICROGA_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
option(MICROGA_MPI "Spread `microga batch` over MPI ranks (needs an MPI such as Open MPI)" OFF)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(CCD REQUIRED IMPORTED_TARGET ccd)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(XML2 REQUIRED IMPORTED_TARGET libxml-2.0)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
# reading JSON back (batch reads its runs' summary.json); writing is our own
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)

add_compile_options(-Wall -Wextra -Werror)
add_compile_definitions(_POSIX_C_SOURCE=200809L)
if(MICROGA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# every module in src/ except the entry point forms the core library; the
# folders are layers (base, model, sim, search, io, run, cli: each uses only
# those before it, checked by tests/layers.py)
set(MICROGA_LAYERS base model sim search io run cli)
set(MICROGA_SOURCES)
foreach(layer ${MICROGA_LAYERS})
  file(GLOB layer_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${layer}/*.c)
  list(APPEND MICROGA_SOURCES ${layer_sources})
endforeach()
list(REMOVE_ITEM MICROGA_SOURCES ${CMAKE_SOURCE_DIR}/src/cli/main.c)
if(NOT MICROGA_MPI)
  list(REMOVE_ITEM MICROGA_SOURCES ${CMAKE_SOURCE_DIR}/src/cli/cli_batch_mpi.c)
endif()
add_library(microga_core STATIC ${MICROGA_SOURCES})
target_include_directories(microga_core PUBLIC ${CMAKE_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_SOURCE_DIR}/src
                                                ${CMAKE_BINARY_DIR}/generated)
# generated/build_id.h: MICROGA_BUILD_ID, recomputed at every build
# (scripts/build_id.cmake); `microga batch` keeps a run only under the same id
add_custom_target(microga_build_id
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DOUT=${CMAKE_BINARY_DIR}/generated/build_id.h
          "-DTOOLCHAIN=${CMAKE_C_COMPILER_ID} ${CMAKE_C_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} ode ${ODE_VERSION} ccd ${CCD_VERSION}"
          -P ${CMAKE_SOURCE_DIR}/scripts/build_id.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/build_id.h
  COMMENT "build id")
add_dependencies(microga_core microga_build_id)
target_compile_definitions(microga_core PRIVATE
  MICROGA_VERSION="${PROJECT_VERSION}"
  MICROGA_SOURCE_WORLDS="${CMAKE_SOURCE_DIR}/worlds"
  MICROGA_INSTALL_WORLDS="${CMAKE_INSTALL_FULL_DATADIR}/microga/worlds")
# OSMesa is dlopen'd when a picture is rendered (src/io/render.c): only its headers here
target_include_directories(microga_core PRIVATE ${OSMESA_INCLUDE_DIRS})
# also the fuzzing build's instrumented copy of the core (tests/fuzz)
set(MICROGA_CORE_LIBS PkgConfig::ODE PkgConfig::CCD PkgConfig::XML2 PkgConfig::PNG PkgConfig::CJSON
                      m ${CMAKE_DL_LIBS})
target_link_libraries(microga_core PUBLIC ${MICROGA_CORE_LIBS})
if(MICROGA_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  target_compile_definitions(microga_core PUBLIC MICROGA_MPI=1)
  target_link_libraries(microga_core PUBLIC MPI::MPI_C)
endif()

add_executable(microga src/cli/main.c)
target_link_libraries(microga PRIVATE microga_core)
target_compile_definitions(microga PRIVATE MICROGA_VERSION="${PROJECT_VERSION}")

# the binary, its man page and the worlds it finds at MICROGA_INSTALL_WORLDS
# (or, relocated, at <prefix>/bin/../share/microga/worlds)
install(TARGETS microga RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES docs/microga.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(DIRECTORY worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/microga/worlds)

if(MICROGA_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MICROGA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
# bench/bench.sh builds `mgbench` by name; never part of the default build
add_subdirectory(bench EXCLUDE_FROM_ALL)
