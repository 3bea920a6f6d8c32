add_library(granpack_md STATIC engine.cpp engine_threads.cpp engine_kernels.cpp equilibrium.cpp
                              health.cpp relax.cpp touching_avx512.cpp integrate_avx512.cpp)
# The vector pass 1, drift and kick get AVX-512 for their own files only (engine_kernels.cpp
# puts them in the Engine's table when the CPU has it).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(touching_avx512.cpp integrate_avx512.cpp PROPERTIES COMPILE_OPTIONS
                                                             "-mavx512f;-ffp-contract=off")
endif()
target_link_libraries(granpack_md PUBLIC granpack_neighbor granpack_contact OpenMP::OpenMP_CXX)
target_link_libraries(granpack_md PRIVATE fmt::fmt)
