# Layers, bottom up. Each folder builds one static library and says what it may call.
# GRANPACK_SKIP_LAYERS leaves layers out (for work on one layer while another is mid-edit).
set(GRANPACK_SKIP_LAYERS "" CACHE STRING "layers not to configure")
include_directories(${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
foreach(layer geometry contact neighbor md edmd analysis rigidity io protocol study python cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt AND NOT layer IN_LIST GRANPACK_SKIP_LAYERS)
    add_subdirectory(${layer})
  endif()
endforeach()
