# What the harness asks of the machine: child processes and the bus served to them, Ctrl-C and SIGTERM, the output
# folder one process holds, a file's SHA-256, and CSV tables read and written.
add_library(pta_harness_io child_process.cpp interrupt.cpp output_folder.cpp file_digest.cpp csv.cpp)
target_include_directories(pta_harness_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pta_harness_io PUBLIC pta_files pta_transport pta_plant_file spdlog::spdlog PRIVATE OpenSSL::Crypto)
