# `import pta` (docs/python.md): the harness's library as a Python module for Debian's python3. In the build tree it
# lies where `cmake --install` puts it, PREFIX/lib/python3.X/dist-packages, so it finds the programs in ../../../bin.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3) # Debian's, whose dist-packages the install serves
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 REQUIRED CONFIG)
set(PTA_PYTHON_DIR lib/python3.${Python_VERSION_MINOR}/dist-packages)
pybind11_add_module(pta pta_module.cpp)
target_link_libraries(pta PRIVATE pta_harness_lib pta_plant_file)
set_target_properties(pta PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${PTA_PYTHON_DIR})
install(TARGETS pta LIBRARY DESTINATION ${PTA_PYTHON_DIR})
set(PTA_PYTHON_DIR ${PTA_PYTHON_DIR} PARENT_SCOPE) # tests/python imports it from the build tree
# Package metadata beside the module, so that importlib.metadata and `pip show pta` know its name and version.
set(PTA_DIST_INFO ${PROJECT_BINARY_DIR}/${PTA_PYTHON_DIR}/pta-${PROJECT_VERSION}.dist-info)
file(WRITE ${PTA_DIST_INFO}/METADATA
     "Metadata-Version: 2.1\nName: pta\nVersion: ${PROJECT_VERSION}\n"
     "Summary: PTA hardware-in-the-loop test harness: run scenarios, simulate plants, diagnose recordings\n"
     "Requires-Python: >=3.9\nRequires-Dist: numpy\n")
file(WRITE ${PTA_DIST_INFO}/INSTALLER "cmake\n")
install(DIRECTORY ${PTA_DIST_INFO} DESTINATION ${PTA_PYTHON_DIR})
