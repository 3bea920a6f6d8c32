# protocol/ tests: recipes, parameters and stages, the pressure path, treatment II, the
# divalent stability test, the moduli check; small end-to-end packings against the paper.
granpack_add_test(test_endtoend ${CMAKE_CURRENT_SOURCE_DIR}/test_endtoend.cpp
                  LIBS granpack_protocol granpack_analysis LABEL e2e)
# The format-1 file remade bit for bit is a comparison with a committed file: golden.
granpack_add_test(test_recipe ${CMAKE_CURRENT_SOURCE_DIR}/test_recipe.cpp LIBS granpack_protocol
                  granpack_io GOLDEN Provenance.ReadsFormat1AndRemakesItBitForBit)
# The MD switch on two spheres is quick; the test on a prepared packing of 256 is end to end.
granpack_add_test(test_divalent ${CMAKE_CURRENT_SOURCE_DIR}/test_divalent.cpp LIBS granpack_protocol
                  E2E DivalentTest.*)
granpack_add_test(test_treatment2 ${CMAKE_CURRENT_SOURCE_DIR}/test_treatment2.cpp
                  LIBS granpack_protocol)
granpack_add_test(test_pressure_path ${CMAKE_CURRENT_SOURCE_DIR}/test_pressure_path.cpp
                  LIBS granpack_protocol granpack_io)
granpack_add_test(test_moduli_check ${CMAKE_CURRENT_SOURCE_DIR}/test_moduli_check.cpp
                  LIBS granpack_protocol)
# The generated documentation (docs/PARAMETERS.md, docs/STAGES.md): the Docs.* tests of
# test_recipe compare the files with it; scripts/regen_docs.sh builds and runs this tool,
# which rewrites them.
add_executable(regen_docs ${CMAKE_CURRENT_SOURCE_DIR}/regen_docs.cpp)
target_link_libraries(regen_docs PRIVATE granpack_protocol)
target_compile_definitions(regen_docs PRIVATE GRANPACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
granpack_add_test(test_peer_benchmark ${CMAKE_CURRENT_SOURCE_DIR}/test_peer_benchmark.cpp
                  LIBS granpack_protocol)
