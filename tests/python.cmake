# Python-side checks (issue 7), run with Debian's /usr/bin/python3: the worked example of
# docs/python.md against `granpack analyze --json`, the module, the command line's formats,
# and the .vtu read by VTK (skipped, exit 77, without python3-vtk9).
set(GRANPACK_TEST_PYTHON /usr/bin/python3)
if(TARGET granpack)
  foreach(t test_cli test_vtu)
    string(REPLACE "test_" "python_" name ${t})
    add_test(NAME ${name}
             COMMAND ${GRANPACK_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/${t}.py
                     --granpack $<TARGET_FILE:granpack>)
    set_tests_properties(${name} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77
                         ENVIRONMENT "OMP_NUM_THREADS=1")
  endforeach()
  if(TARGET granpack_python)
    foreach(t test_module test_example test_prepare)
      string(REPLACE "test_" "python_" name ${t})
      add_test(NAME ${name}
               COMMAND ${GRANPACK_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/${t}.py
                       --granpack $<TARGET_FILE:granpack>)
      set_tests_properties(${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
        "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GRANPACK_SOURCE_DIR=${CMAKE_SOURCE_DIR};OMP_NUM_THREADS=1")
    endforeach()
  endif()
endif()
