# study/ (granpack paper's scheduler and results.json), with a stand-in for the work on a sample.
granpack_add_test(test_study ${CMAKE_CURRENT_SOURCE_DIR}/test_study.cpp
                  LIBS granpack_study granpack_io granpack_protocol)
