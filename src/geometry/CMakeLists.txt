add_library(granpack_geometry STATIC lattice.cpp pair_search.cpp size_distribution.cpp renumber.cpp state_check.cpp
            steinhardt.cpp voronoi.cpp)
target_link_libraries(granpack_geometry PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# voro++ (Debian voro++-dev, no CMake package): the radical Voronoi neighbours.
find_path(VORO_INCLUDE_DIR voro++/voro++.hh REQUIRED)
find_library(VORO_LIBRARY voro++ REQUIRED)
target_include_directories(granpack_geometry SYSTEM PRIVATE ${VORO_INCLUDE_DIR})
target_link_libraries(granpack_geometry PRIVATE ${VORO_LIBRARY})
target_include_directories(granpack_geometry PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
