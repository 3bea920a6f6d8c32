# contact/ owns the contact law, the contacts a packing's overlaps imply and the stress of
# contact forces. It calls only geometry/.
add_library(granpack_contact STATIC overlaps.cpp stress.cpp lanes.cpp lanes_avx2.cpp
                                    lanes_avx512.cpp)
target_link_libraries(granpack_contact PUBLIC granpack_geometry)
# The lane kernels get their ISA per file (the rest of the build stays generic x86-64; lanes.cpp
# picks one at run time). -ffp-contract=off (also set at the top level): fused multiply-adds would
# change the bits. No -mno-fma: clang then drops AVX-512F too (it depends on FMA there); neither
# -mavx2 nor -mavx512f enables FMA in GCC, and the contraction is off anyway.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(lanes_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-ffp-contract=off")
  set_source_files_properties(lanes_avx512.cpp PROPERTIES COMPILE_OPTIONS
                                                          "-mavx512f;-ffp-contract=off")
endif()
