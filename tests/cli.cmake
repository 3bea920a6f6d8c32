# Command-line end-to-end tests.
add_test(NAME paper_small_preset
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/paper_preset.sh $<TARGET_FILE:granpack>)
set_tests_properties(paper_small_preset PROPERTIES TIMEOUT 900)
add_test(NAME paper_sizes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/paper_sizes.sh $<TARGET_FILE:granpack>)
set_tests_properties(paper_sizes PROPERTIES TIMEOUT 600)
# granpack paper --mechanics: the cycle of A at n = 108 and its report.
add_test(NAME paper_mechanics
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/paper_mechanics.sh $<TARGET_FILE:granpack>)
set_tests_properties(paper_mechanics PROPERTIES TIMEOUT 300)
# `granpack paper` over 3 MPI ranks (only when CMake found MPI).
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  add_test(NAME paper_mpi
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/paper_mpi.sh $<TARGET_FILE:granpack>
                   ${MPIEXEC_EXECUTABLE})
  set_tests_properties(paper_mpi PROPERTIES TIMEOUT 120)
endif()
# Same bits as before for the shipped recipes at n = 500 (digests of one build configuration:
# a -march=native build computes other bits, so the guard is only registered without it).
if(NOT GRANPACK_NATIVE)
  add_test(NAME recipes_same_bits
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/digest.sh $<TARGET_FILE:granpack>)
  set_tests_properties(recipes_same_bits PROPERTIES TIMEOUT 600)
  # The same digests with the scalar code everywhere (GRANPACK_KERNEL=scalar: the contact law,
  # pass 1, drift and kick one sphere or pair at a time), so the vector paths are checked
  # against the scalar ones on whole runs, not only on the cases of the unit tests.
  add_test(NAME recipes_same_bits_scalar
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/digest.sh $<TARGET_FILE:granpack>)
  set_tests_properties(recipes_same_bits_scalar PROPERTIES TIMEOUT 600
                       ENVIRONMENT GRANPACK_KERNEL=scalar)
endif()
add_test(NAME moduli_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/moduli.sh $<TARGET_FILE:granpack>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(moduli_cli PROPERTIES TIMEOUT 120)
# granpack sensitivity: D at n = 108, mu and zeta varied, paired rows, reuse.
add_test(NAME sensitivity_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sensitivity.sh $<TARGET_FILE:granpack>)
set_tests_properties(sensitivity_cli PROPERTIES TIMEOUT 300)
