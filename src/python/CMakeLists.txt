# python/ owns the pybind11 module `granpack` (docs/python.md). Built against Debian's
# /usr/bin/python3, which has numpy (the python3 on PATH may be a bare pyenv interpreter).
option(GRANPACK_PYTHON "Build the Python module granpack" ON)
if(NOT GRANPACK_PYTHON)
  return()
endif()
set(GRANPACK_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the module is built for")
set(PYTHON_EXECUTABLE ${GRANPACK_PYTHON_EXECUTABLE} CACHE FILEPATH "" FORCE)
set(Python_EXECUTABLE ${GRANPACK_PYTHON_EXECUTABLE} CACHE FILEPATH "" FORCE)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "granpack: pybind11 not found, the Python module is not built")
  return()
endif()

# A shared module can only take position-independent code: the layers it links are built
# with -fPIC (no cost to speak of on x86-64).
foreach(lib granpack_geometry granpack_contact granpack_neighbor granpack_md granpack_edmd
            granpack_analysis granpack_rigidity granpack_io granpack_protocol)
  if(TARGET ${lib})
    set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
endforeach()

# The package lands in ${CMAKE_BINARY_DIR}/python/granpack: PYTHONPATH=<build>/python imports it.
set(GRANPACK_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/granpack)
pybind11_add_module(granpack_python module.cpp)
set_target_properties(granpack_python PROPERTIES OUTPUT_NAME _granpack
                      LIBRARY_OUTPUT_DIRECTORY ${GRANPACK_PYTHON_PACKAGE_DIR})
target_link_libraries(granpack_python PRIVATE granpack_protocol granpack_io granpack_analysis
                      granpack_rigidity nlohmann_json::nlohmann_json)
# configure_file re-runs when __init__.py changes (a post-build copy missed edits of it alone).
configure_file(granpack/__init__.py ${GRANPACK_PYTHON_PACKAGE_DIR}/__init__.py COPYONLY)

# cmake --install: the package into PREFIX/GRANPACK_PYTHON_INSTALL_DIR (Debian's /usr/local
# python3 also looks in lib/python3/dist-packages), the plotting script into share/granpack.
set(GRANPACK_PYTHON_INSTALL_DIR
    lib/python${PYTHON_VERSION_MAJOR}.${PYTHON_VERSION_MINOR}/site-packages
    CACHE STRING "where cmake --install puts the granpack package, relative to the prefix")
install(TARGETS granpack_python LIBRARY DESTINATION ${GRANPACK_PYTHON_INSTALL_DIR}/granpack)
install(FILES granpack/__init__.py DESTINATION ${GRANPACK_PYTHON_INSTALL_DIR}/granpack)
install(FILES ${CMAKE_SOURCE_DIR}/scripts/plot.py DESTINATION share/granpack)
