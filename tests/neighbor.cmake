# neighbor/ tests: the Verlet list against brute force, its history and its rebuild criterion.
granpack_add_test(test_neighbor ${CMAKE_CURRENT_SOURCE_DIR}/test_neighbor.cpp
                  LIBS granpack_neighbor)
