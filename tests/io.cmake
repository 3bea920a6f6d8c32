# io/ formats: the text reader, LAMMPS data and dump, extended XYZ, VTK XML, pictures. The two
# round trips over many random packings and the picture of 4000 spheres are slow under ASan.
granpack_add_test(test_formats ${CMAKE_CURRENT_SOURCE_DIR}/test_formats.cpp
                  ${CMAKE_CURRENT_SOURCE_DIR}/test_lammps_dump.cpp
                  LIBS granpack_io granpack_protocol granpack_analysis
                  SLOW Formats.TextRoundTripsAreExact Formats.DumpRoundTripIsExactToAFewUlps
                       Formats.RenderShowsColouredSpheresAndRattlers)
# io/ entry checks: forged HDF5 files and impossible text files are refused; the inputs the
# fuzz targets once crashed on (tests/fuzz_regressions/) are refused cleanly.
granpack_add_test(test_read_checks ${CMAKE_CURRENT_SOURCE_DIR}/test_read_checks.cpp
                  LIBS granpack_io granpack_geometry)
target_include_directories(test_read_checks PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(test_read_checks PRIVATE ${HDF5_C_LIBRARIES})
# Bad-input suite: hostile files, recipes and options fed to the granpack binary; each must
# exit 2 naming file and field, within 30 s, leaving an existing output unchanged. Quick: unit.
granpack_add_command_test(NAME badinput LABEL unit TIMEOUT 900
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/badinput/run.sh $<TARGET_FILE:granpack>)
# GCC's -Wmaybe-uninitialized misfires inside libstdc++'s <regex> under the sanitizers' -O1
# instrumentation (GRANPACK_SANITIZE): not a defect of ours, but -Werror would stop the build.
if(GRANPACK_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(test_formats PRIVATE -Wno-maybe-uninitialized)
endif()
