# libFuzzer targets (configure with -DMICROGA_FUZZ=ON and CC=clang; see
# scripts/fuzz). The core sources are compiled a second time into
# microga_fuzzcore with coverage instrumentation, so the default build and
# its microga_core library stay exactly as they are.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MICROGA_FUZZ needs clang (libFuzzer): configure with CC=clang")
endif()

set(MICROGA_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                            -fno-omit-frame-pointer)

add_library(microga_fuzzcore STATIC ${MICROGA_SOURCES})
target_include_directories(microga_fuzzcore PUBLIC ${CMAKE_SOURCE_DIR}/include
                                            PRIVATE ${CMAKE_SOURCE_DIR}/src
                                                    ${CMAKE_BINARY_DIR}/generated)
add_dependencies(microga_fuzzcore microga_build_id) # generated/build_id.h
target_compile_definitions(microga_fuzzcore PRIVATE
  MICROGA_VERSION="${PROJECT_VERSION}"
  MICROGA_SOURCE_WORLDS="${CMAKE_SOURCE_DIR}/worlds"
  MICROGA_INSTALL_WORLDS="${CMAKE_INSTALL_FULL_DATADIR}/microga/worlds")
target_compile_options(microga_fuzzcore PRIVATE -fsanitize=fuzzer-no-link ${MICROGA_FUZZ_SANITIZERS})
target_link_libraries(microga_fuzzcore PUBLIC ${MICROGA_CORE_LIBS} PkgConfig::OSMESA)

foreach(target world chromosome plan calibration statelog eval checkpoint)
  add_executable(fuzz_${target} fuzz_${target}.c)
  target_include_directories(fuzz_${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer ${MICROGA_FUZZ_SANITIZERS})
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer ${MICROGA_FUZZ_SANITIZERS})
  target_link_libraries(fuzz_${target} PRIVATE microga_fuzzcore)
endforeach()
