granpack_add_test(test_md ${CMAKE_CURRENT_SOURCE_DIR}/test_md.cpp
                  LIBS granpack_protocol granpack_io granpack_analysis)
granpack_add_test(test_md_threads ${CMAKE_CURRENT_SOURCE_DIR}/test_md_threads.cpp
                  LIBS granpack_md)
