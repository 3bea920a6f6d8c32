# Soft-sphere MD speed: the force loop on a dense 4000-sphere packing (the timed phase of the
# LAMMPS peer input) and the neighbour build; `bench_md iso-compress` repeats the CLI's timed run.
add_executable(bench_md ${CMAKE_CURRENT_SOURCE_DIR}/bench_md.cpp)
target_link_libraries(bench_md PRIVATE granpack_protocol granpack_io benchmark::benchmark)
# The cost of one OpenMP region with one barrier: the floor under a threaded step.
add_executable(bench_omp_region ${CMAKE_CURRENT_SOURCE_DIR}/omp_region_latency.cpp)
target_link_libraries(bench_omp_region PRIVATE OpenMP::OpenMP_CXX)
