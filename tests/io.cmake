# io/ formats (issue 7): the text reader, LAMMPS data and dump, extended XYZ, VTK XML, pictures.
granpack_add_test(test_formats ${CMAKE_CURRENT_SOURCE_DIR}/test_formats.cpp
                  ${CMAKE_CURRENT_SOURCE_DIR}/test_lammps_dump.cpp
                  LIBS granpack_io granpack_protocol granpack_analysis)
