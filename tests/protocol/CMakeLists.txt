# The codec against an independent decoder: Debian's python3-canmatrix (installed by ci/deps-integration).
add_executable(write_sample_frames write_sample_frames.cpp)
target_link_libraries(write_sample_frames PRIVATE pta_protocol)
add_test(NAME protocol.canmatrix_decodes_what_the_codec_wrote
         COMMAND sh -c "$0 $1/frames.log $1/frames.csv && /usr/bin/python3 $2 $3 $1/frames.log $1/frames.csv"
                 $<TARGET_FILE:write_sample_frames> ${CMAKE_CURRENT_BINARY_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/canmatrix_agrees.py ${PROJECT_SOURCE_DIR}/protocol/pta.dbc)
set_tests_properties(protocol.canmatrix_decodes_what_the_codec_wrote PROPERTIES LABELS "integration")

# Load on a live pta-bus (tests/integration/bus/bus_load.py).
add_executable(bus_load bus_load.cpp)
target_link_libraries(bus_load PRIVATE pta_transport nlohmann_json::nlohmann_json)
