# The HDF5 packing file (packing_file.cpp, docs/FORMAT.md), the exchange formats of
# docs/IMPORT_EXPORT.md read and written through one text reader (text_file.cpp: formats.cpp for
# LAMMPS data, extended XYZ and VTK XML; lammps_dump.cpp; formats_picture.cpp: render, PNG), and
# the files granpack ships (shipped_files.cpp: scripts/, data/).
find_package(PNG REQUIRED)
add_library(granpack_io STATIC packing_file.cpp text_file.cpp formats.cpp lammps_dump.cpp
                               formats_picture.cpp shipped_files.cpp validate.cpp)
target_include_directories(granpack_io PRIVATE ${HDF5_INCLUDE_DIRS})
# contact/ for contacts rebuilt from overlaps (io::rebuild_contacts); analysis/ for the .vtu
# per-sphere fields and pictures.
target_link_libraries(granpack_io PUBLIC granpack_geometry fmt::fmt PRIVATE ${HDF5_C_LIBRARIES}
                      granpack_analysis granpack_contact PNG::PNG)
target_compile_definitions(granpack_io PRIVATE ${HDF5_DEFINITIONS})
# A binary run from its build tree finds scripts/ and data/ in the source tree.
set_source_files_properties(shipped_files.cpp PROPERTIES
                            COMPILE_DEFINITIONS GRANPACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# An installed binary finds them in PREFIX/share/granpack (plot.py is installed with the
# Python module, src/python/CMakeLists.txt).
install(FILES ${CMAKE_SOURCE_DIR}/scripts/paper_report.py ${CMAKE_SOURCE_DIR}/scripts/mechanics_report.py
              ${CMAKE_SOURCE_DIR}/data/paper_targets.json
        DESTINATION share/granpack)
