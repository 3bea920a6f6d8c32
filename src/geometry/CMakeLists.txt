add_library(granpack_geometry STATIC lattice.cpp pair_search.cpp size_distribution.cpp state_check.cpp
            steinhardt.cpp)
target_link_libraries(granpack_geometry PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
target_include_directories(granpack_geometry PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
