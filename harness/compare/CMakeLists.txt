# Two controller builds run on the same scenarios and what differs between them (pta-harness compare).
add_library(pta_compare compare.cpp)
add_dependencies(pta_compare pta_version_header)
target_link_libraries(pta_compare PUBLIC pta_run)
