# io/ formats (issue 7): the text reader, LAMMPS data and dump, extended XYZ, VTK XML, pictures.
granpack_add_test(test_formats ${CMAKE_CURRENT_SOURCE_DIR}/test_formats.cpp
                  ${CMAKE_CURRENT_SOURCE_DIR}/test_lammps_dump.cpp
                  LIBS granpack_io granpack_protocol granpack_analysis)
# io/ entry checks (issue 16): forged HDF5 files and impossible text files are refused.
granpack_add_test(test_read_checks ${CMAKE_CURRENT_SOURCE_DIR}/test_read_checks.cpp
                  LIBS granpack_io granpack_geometry)
target_include_directories(test_read_checks PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(test_read_checks PRIVATE ${HDF5_C_LIBRARIES})
# Bad-input suite (issue 16): hostile files, recipes and options fed to the granpack binary;
# each must exit 2 naming file and field, within 30 s, leaving an existing output unchanged.
add_test(NAME badinput COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/badinput/run.sh
                               $<TARGET_FILE:granpack>)
set_tests_properties(badinput PROPERTIES TIMEOUT 900 LABELS badinput)
# GCC's -Wmaybe-uninitialized misfires inside libstdc++'s <regex> under the sanitizers' -O1
# instrumentation (GRANPACK_SANITIZE): not a defect of ours, but -Werror would stop the build.
if(GRANPACK_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(test_formats PRIVATE -Wno-maybe-uninitialized)
endif()
