add_executable(granpack main.cpp commands.cpp prepare.cpp progress.cpp summary.cpp format_commands.cpp paper.cpp)
target_link_libraries(granpack PRIVATE granpack_protocol granpack_io granpack_analysis granpack_rigidity
                      CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
set_target_properties(granpack PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# granpack plot finds scripts/plot.py in the source tree when it is not installed.
set_source_files_properties(format_commands.cpp PROPERTIES COMPILE_DEFINITIONS GRANPACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_definitions(granpack PRIVATE GRANPACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
install(TARGETS granpack RUNTIME DESTINATION bin)
if(MPI_CXX_FOUND)
  target_compile_definitions(granpack PRIVATE GRANPACK_HAVE_MPI)
  target_link_libraries(granpack PRIVATE MPI::MPI_CXX)
endif()
