cmake_minimum_required(VERSION 3.25)
project(pta_harness VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every program in one folder: the harness starts the bus, the emulator and the controller from beside itself.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# The libraries link into the Python module (python/) as well as into the programs; without interposition, which
# neither uses, -fPIC code is as fast as the -fPIE it replaces.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)

option(PTA_WERROR "Treat warnings as errors" OFF)
option(PTA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(PTA_WERROR)
  add_compile_options(-Werror)
endif()
if(PTA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer (clang): the code under test carries coverage counters; tests/fuzz links the fuzzer's main.
option(PTA_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; with PTA_SANITIZE)" OFF)
# The asan and pgo presets run the unit, cli (and fuzz or bench) tests only: their builds skip the programs only the
# integration tests use, and asan the benchmarks, which measure nothing under a sanitizer (ci/test's time).
option(PTA_INTEGRATION_TESTS "Build the integration, scenario, diagnosis and vcan tests and their programs" ON)
if(PTA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PTA_FUZZ needs clang (libFuzzer); CMAKE_CXX_COMPILER is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
# GCC's profile-guided optimisation in two builds of one tree (ci/build-pgo): `generate` compiles counters into every
# object and a training run leaves its profile beside the objects; `use` compiles again with it.
set(PTA_PGO "" CACHE STRING "profile-guided optimisation: generate, use, or empty for none")
if(PTA_PGO STREQUAL "generate")
  add_compile_options(-fprofile-generate)
  add_link_options(-fprofile-generate)
elseif(PTA_PGO STREQUAL "use")
  # Code the training did not run stays optimised as without a profile; a file it never reached has none.
  add_compile_options(-fprofile-use -fprofile-partial-training -Wno-missing-profile)
elseif(NOT PTA_PGO STREQUAL "")
  message(FATAL_ERROR "PTA_PGO is '${PTA_PGO}': expected generate, use or empty")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBYAML REQUIRED IMPORTED_TARGET yaml-0.1)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(ZLIB REQUIRED)

enable_testing()

# Headers the build writes (pta_version.hpp, protocol/pta_frames.hpp), shared by common/ and protocol/.
set(PTA_GENERATED ${PROJECT_BINARY_DIR}/generated)

add_subdirectory(common)
add_subdirectory(model)
add_subdirectory(protocol)
add_subdirectory(controller)
add_subdirectory(emulator)
add_subdirectory(diagnose)
add_subdirectory(harness)
add_subdirectory(tests)
if(NOT PTA_SANITIZE)
  add_subdirectory(bench)
  add_subdirectory(python) # a sanitized module would need a sanitized interpreter
  if(PTA_INTEGRATION_TESTS)
    add_subdirectory(tests/python)
  endif()
endif()

# cmake --install: the programs (side by side: the harness starts the others from beside itself), pta.dbc, the
# example scenarios with their plants and controllers, the docs, and a bash completion script per program generated
# from its own CLI11 definitions (PROGRAM --bash-completion).
include(GNUInstallDirs)
set(PTA_PROGRAMS pta-harness pta-bus pta-emulator pta-controller)
install(TARGETS ${PTA_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES protocol/pta.dbc DESTINATION ${CMAKE_INSTALL_DATADIR}/pta-harness)
install(DIRECTORY scenarios DESTINATION ${CMAKE_INSTALL_DATADIR}/pta-harness)
# examples/pytest finds the scenarios beside it: PREFIX/share/pta-harness/{examples/pytest,scenarios}.
install(DIRECTORY examples DESTINATION ${CMAKE_INSTALL_DATADIR}/pta-harness)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
set(PTA_COMPLETIONS)
foreach(program ${PTA_PROGRAMS})
  set(script ${PROJECT_BINARY_DIR}/completions/${program})
  add_custom_command(OUTPUT ${script}
                     COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/completions
                     COMMAND $<TARGET_FILE:${program}> --bash-completion > ${script}
                     DEPENDS ${program} COMMENT "bash completion for ${program}")
  list(APPEND PTA_COMPLETIONS ${script})
endforeach()
add_custom_target(pta_completions ALL DEPENDS ${PTA_COMPLETIONS})
install(FILES ${PTA_COMPLETIONS} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
# A man page per program and per command of it (pta-harness-run(1), ...), written by the program itself from the
# definitions its --help shows (`--man-pages DIR`, common/program): the two cannot disagree.
set(PTA_MAN_PAGES)
foreach(program ${PTA_PROGRAMS})
  set(stamp ${PROJECT_BINARY_DIR}/man/${program}.stamp)
  add_custom_command(OUTPUT ${stamp}
                     COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/man
                     COMMAND $<TARGET_FILE:${program}> --man-pages ${PROJECT_BINARY_DIR}/man
                     COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
                     DEPENDS ${program} COMMENT "man pages of ${program}")
  list(APPEND PTA_MAN_PAGES ${stamp})
endforeach()
add_custom_target(pta_man_pages ALL DEPENDS ${PTA_MAN_PAGES})
install(DIRECTORY ${PROJECT_BINARY_DIR}/man/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 FILES_MATCHING PATTERN "*.1")
