# The wire: pta.dbc is the one definition of the frames; the build generates pta_frames.hpp from it.
add_library(pta_dbc dbc.cpp)
target_include_directories(pta_dbc PUBLIC ${PROJECT_SOURCE_DIR})
if(PTA_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 under -fsanitize=address reports a false maybe-uninitialized inside std::regex (GCC bug 105562).
  set_source_files_properties(dbc.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()

add_executable(pta-dbc-header dbc_header.cpp)
target_link_libraries(pta-dbc-header PRIVATE pta_dbc)

add_custom_command(
  OUTPUT ${PTA_GENERATED}/protocol/pta_frames.hpp
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PTA_GENERATED}/protocol
  COMMAND pta-dbc-header ${CMAKE_CURRENT_SOURCE_DIR}/pta.dbc > ${PTA_GENERATED}/protocol/pta_frames.hpp
  DEPENDS pta-dbc-header ${CMAKE_CURRENT_SOURCE_DIR}/pta.dbc
  COMMENT "Generating pta_frames.hpp from pta.dbc")
add_custom_target(pta_frames DEPENDS ${PTA_GENERATED}/protocol/pta_frames.hpp)

add_library(pta_protocol codec.cpp log/candump_log.cpp log/frame_log.cpp socketcand.cpp ${PTA_GENERATED}/protocol/pta_frames.hpp)
target_include_directories(pta_protocol PUBLIC ${PROJECT_SOURCE_DIR} ${PTA_GENERATED})
target_link_libraries(pta_protocol PUBLIC pta_files)

# Transports (Boost.Asio) and the virtual bus server.
find_package(Threads REQUIRED)
add_library(pta_transport transport.cpp bus/bus_server.cpp)
target_link_libraries(pta_transport PUBLIC pta_protocol Boost::headers Threads::Threads)

add_executable(pta-bus bus/bus_main.cpp)
target_link_libraries(pta-bus PRIVATE pta_transport pta_program)
