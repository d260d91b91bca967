# What every program shares, beside the wire: --version (the build's version and git commit, regenerated on every
# build), log levels, exit codes, bash completion (program, exit_codes) and the exact number text and digit writers of
# the recorders (text_digits, header only).
add_custom_target(pta_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${PTA_GENERATED}/pta_version.hpp -P ${PROJECT_SOURCE_DIR}/cmake/pta_version.cmake
  BYPRODUCTS ${PTA_GENERATED}/pta_version.hpp
  COMMENT "Version header (git commit)")
add_library(pta_program program.cpp)
add_dependencies(pta_program pta_version_header)
target_include_directories(pta_program PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${PTA_GENERATED})
target_link_libraries(pta_program PUBLIC CLI11::CLI11 spdlog::spdlog PRIVATE pta_files)

# Files written inside their folder, through no symbolic link, complete or not at all, gzip-compressed on request, and
# read back alike (file_output).
add_library(pta_files file_output.cpp)
target_include_directories(pta_files PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pta_files PRIVATE ZLIB::ZLIB)
