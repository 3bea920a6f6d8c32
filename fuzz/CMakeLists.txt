# libFuzzer targets: the readers of every format granpack takes from a user, built
# with clang -fsanitize=fuzzer,address,undefined (GRANPACK_FUZZ=ON; scripts/fuzz.sh builds and
# runs them with the seed corpora of fuzz/corpus/<target>/).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GRANPACK_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++)")
endif()
include_directories(${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
foreach(target fuzz_packing_h5 fuzz_lammps_dump fuzz_lammps_data fuzz_xyz)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE granpack_io)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(fuzz_recipe fuzz_recipe.cpp)
target_link_libraries(fuzz_recipe PRIVATE granpack_protocol nlohmann_json::nlohmann_json)
target_link_options(fuzz_recipe PRIVATE -fsanitize=fuzzer)
