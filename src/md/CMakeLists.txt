add_library(granpack_md STATIC engine.cpp equilibrium.cpp health.cpp)
target_link_libraries(granpack_md PUBLIC granpack_neighbor granpack_contact OpenMP::OpenMP_CXX)
target_link_libraries(granpack_md PRIVATE fmt::fmt)
