# Physics tests. Each layer owns tests/<layer>.cmake, which adds its GoogleTest executables
# with granpack_add_test(name sources... LIBS libs...).
include(GoogleTest)
function(granpack_add_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE GRANPACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             GRANPACK_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()
foreach(layer geometry contact neighbor md edmd analysis rigidity io protocol study python cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}.cmake)
    if(NOT layer IN_LIST GRANPACK_SKIP_LAYERS)
      include(${CMAKE_CURRENT_SOURCE_DIR}/${layer}.cmake)
    endif()
  endif()
endforeach()
