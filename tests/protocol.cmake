granpack_add_test(test_endtoend ${CMAKE_CURRENT_SOURCE_DIR}/test_endtoend.cpp
                  LIBS granpack_protocol granpack_analysis)
granpack_add_test(test_recipe ${CMAKE_CURRENT_SOURCE_DIR}/test_recipe.cpp LIBS granpack_protocol
                  granpack_io)
granpack_add_test(test_divalent ${CMAKE_CURRENT_SOURCE_DIR}/test_divalent.cpp LIBS granpack_protocol)
granpack_add_test(test_treatment2 ${CMAKE_CURRENT_SOURCE_DIR}/test_treatment2.cpp
                  LIBS granpack_protocol)
granpack_add_test(test_pressure_path ${CMAKE_CURRENT_SOURCE_DIR}/test_pressure_path.cpp
                  LIBS granpack_protocol granpack_io)
granpack_add_test(test_moduli_check ${CMAKE_CURRENT_SOURCE_DIR}/test_moduli_check.cpp
                  LIBS granpack_protocol)
granpack_add_test(test_peer_benchmark ${CMAKE_CURRENT_SOURCE_DIR}/test_peer_benchmark.cpp
                  LIBS granpack_protocol)
