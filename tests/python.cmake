# Python-side checks, run with Debian's /usr/bin/python3 (label e2e unless LABEL says otherwise):
# the worked example of docs/python.md against `granpack analyze --json`, the module, the
# command line's formats, and the .vtu read by VTK (skipped, exit 77, without python3-vtk9).
#   granpack_add_python_test(SCRIPT [LABEL label] [MODULE] [TIMEOUT s])
# runs tests/python/SCRIPT.py --granpack <granpack binary> as test python_<SCRIPT without
# test_>; MODULE: it imports the granpack module (registered only when it is built). Exit 77
# means skipped.
set(GRANPACK_TEST_PYTHON /usr/bin/python3)
function(granpack_add_python_test script)
  cmake_parse_arguments(T "MODULE" "LABEL;TIMEOUT" "" ${ARGN})
  if(NOT TARGET granpack OR (T_MODULE AND NOT TARGET granpack_python))
    return()
  endif()
  if(NOT T_LABEL)
    set(T_LABEL e2e)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set(env "OMP_NUM_THREADS=1")
  if(T_MODULE)
    list(APPEND env "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "GRANPACK_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  endif()
  string(REPLACE "test_" "python_" name ${script})
  granpack_add_command_test(NAME ${name} LABEL ${T_LABEL} TIMEOUT ${T_TIMEOUT}
    COMMAND ${GRANPACK_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/${script}.py
            --granpack $<TARGET_FILE:granpack>
    ENVIRONMENT ${env})
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
endfunction()
granpack_add_python_test(test_cli)
granpack_add_python_test(test_vtu)
granpack_add_python_test(test_module MODULE)
granpack_add_python_test(test_example MODULE)
granpack_add_python_test(test_prepare MODULE)
