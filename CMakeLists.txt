cmake_minimum_required(VERSION 3.22)
project(granpack VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The Python module links the layer libraries into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(GRANPACK_WERROR "Treat warnings as errors" OFF)
option(GRANPACK_NATIVE "Tune for the build machine (-march=native)" OFF)
option(GRANPACK_TESTS "Build the test suite" ON)
option(GRANPACK_BENCH "Build the Google Benchmark cases" ON)
# AddressSanitizer + UndefinedBehaviorSanitizer, any error fatal (.ci/run builds build-asan/):
# catches the out-of-bounds reads and writes, overflows and bad casts that a Release run
# survives silently.
option(GRANPACK_SANITIZE "Build with -fsanitize=address,undefined (-O1 -g)" OFF)
# libFuzzer targets of fuzz/ (clang only): every layer is instrumented for coverage.
option(GRANPACK_FUZZ "Build the libFuzzer targets of fuzz/ (needs clang)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow)
if(GRANPACK_WERROR)
  add_compile_options(-Werror)
endif()
# No fused multiply-add contraction anywhere: the contact law's vector kernels (contact/lanes*)
# must give the scalar reference's bits on every ISA, and a -march=native build would otherwise
# contract the scalar code (and not the kernels) differently.
add_compile_options(-ffp-contract=off)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
if(GRANPACK_NATIVE)
  add_compile_options(-march=native)
endif()
if(GRANPACK_SANITIZE OR GRANPACK_FUZZ)
  set(GRANPACK_SAN_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
                         -fno-omit-frame-pointer)
  if(GRANPACK_FUZZ)
    list(APPEND GRANPACK_SAN_FLAGS -fsanitize=fuzzer-no-link)
  endif()
  add_compile_options(${GRANPACK_SAN_FLAGS})
  add_link_options(-fsanitize=address,undefined)
  set(CMAKE_CXX_FLAGS_RELEASE "-O1 -g -DNDEBUG")
  set(CMAKE_C_FLAGS_RELEASE "-O1 -g -DNDEBUG")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
# Optional: with MPI, `granpack paper` under mpirun spreads its samples over the ranks.
find_package(MPI COMPONENTS CXX)

configure_file(src/version.hpp.in ${CMAKE_BINARY_DIR}/generated/granpack/version.hpp @ONLY)

# One static library per layer; each folder's CMakeLists.txt lists its sources.
add_subdirectory(src)
if(GRANPACK_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(GRANPACK_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(GRANPACK_FUZZ)
  add_subdirectory(fuzz)
endif()
