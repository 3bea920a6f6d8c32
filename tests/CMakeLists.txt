# Physics tests. Each layer owns tests/<layer>.cmake, which adds its tests with the functions
# below; each test gets exactly one CTest label, the one that says when it runs:
#   unit    quick tests (the bad-input suite too): every build, and .ci/run's sanitizer build
#   slow    unit tests that take over 100 s under AddressSanitizer: not in the sanitizer build
#   e2e     end-to-end runs (presets, studies, the Python checks, command-line runs)
#   golden  bit-for-bit comparisons with committed values (the recipe digests, format-1 file)
# `ctest --test-dir build -L unit` runs the quick ones; plain ctest runs them all.
#
#   granpack_add_test(NAME SOURCES... LIBS LIBS... [LABEL label]
#                     [UNIT|SLOW|E2E|GOLDEN Suite.Case...])
#     a GoogleTest executable; its cases get LABEL (default unit), except those listed after
#     one of the other label keywords (gtest filter patterns: Suite.Case, Suite.*).
#   granpack_add_command_test(NAME name LABEL label [TIMEOUT s] COMMAND command...
#                             [ENVIRONMENT VAR=value...])
#     a script or command-line run, passing when the command exits 0 (other properties:
#     set_tests_properties after it).
#   granpack_add_python_test(SCRIPT [LABEL label] [MODULE] [TIMEOUT s]) (tests/python.cmake)
include(GoogleTest)
set(GRANPACK_TEST_LABELS unit slow e2e golden)

function(granpack_check_test_label label)
  if(NOT label IN_LIST GRANPACK_TEST_LABELS)
    message(FATAL_ERROR "test label '${label}' is not one of ${GRANPACK_TEST_LABELS}")
  endif()
endfunction()

function(granpack_add_test name)
  cmake_parse_arguments(T "" "LABEL" "LIBS;UNIT;SLOW;E2E;GOLDEN" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  granpack_check_test_label(${T_LABEL})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE GRANPACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             GRANPACK_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # One discovery per label: the listed cases with their label, then the rest with T_LABEL
  # (a negative filter), so every case is registered once, with one label.
  set(listed "")
  foreach(label IN LISTS GRANPACK_TEST_LABELS)
    string(TOUPPER ${label} key)
    if(T_${key})
      if(label STREQUAL T_LABEL)
        message(FATAL_ERROR "${name}: cases listed under ${key} already get ${label}")
      endif()
      list(JOIN T_${key} ":" filter)
      gtest_discover_tests(${name} TEST_FILTER "${filter}" DISCOVERY_TIMEOUT 60
                           PROPERTIES TIMEOUT 900 LABELS ${label})
      list(APPEND listed ${T_${key}})
    endif()
  endforeach()
  set(rest "")
  if(listed)
    list(JOIN listed ":" filter)
    set(rest TEST_FILTER "-${filter}")
  endif()
  gtest_discover_tests(${name} ${rest} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 900 LABELS ${T_LABEL})
endfunction()

function(granpack_add_command_test)
  cmake_parse_arguments(T "" "NAME;LABEL;TIMEOUT" "COMMAND;ENVIRONMENT" ${ARGN})
  if(NOT T_NAME OR NOT T_COMMAND OR T_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "granpack_add_command_test(NAME name LABEL label COMMAND ...): "
                        "${T_NAME} ${T_UNPARSED_ARGUMENTS}")
  endif()
  granpack_check_test_label("${T_LABEL}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 900)
  endif()
  add_test(NAME ${T_NAME} COMMAND ${T_COMMAND})
  set_tests_properties(${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS ${T_LABEL})
  if(T_ENVIRONMENT)
    set_tests_properties(${T_NAME} PROPERTIES ENVIRONMENT "${T_ENVIRONMENT}")
  endif()
endfunction()

foreach(layer geometry contact neighbor md edmd analysis rigidity io protocol study python cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}.cmake)
    if(NOT layer IN_LIST GRANPACK_SKIP_LAYERS)
      include(${CMAKE_CURRENT_SOURCE_DIR}/${layer}.cmake)
    endif()
  endif()
endforeach()

# A test added with a bare add_test() would have no label and escape every selection: refuse it.
get_property(granpack_tests DIRECTORY PROPERTY TESTS)
foreach(t IN LISTS granpack_tests)
  get_test_property(${t} LABELS labels)
  list(LENGTH labels count)
  if(NOT count EQUAL 1 OR NOT labels IN_LIST GRANPACK_TEST_LABELS)
    message(FATAL_ERROR "test ${t} has labels '${labels}': give it one of ${GRANPACK_TEST_LABELS} "
                        "(tests/CMakeLists.txt)")
  endif()
endforeach()
