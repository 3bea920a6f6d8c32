# geometry/ tests: the periodic cell, the periodic pair search and the Steinhardt kernels.
granpack_add_test(test_geometry ${CMAKE_CURRENT_SOURCE_DIR}/test_geometry.cpp
                  LIBS granpack_geometry granpack_contact)
