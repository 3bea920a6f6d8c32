# Command-line end-to-end tests (label e2e), the digests of the shipped recipes (golden), and
# the moduli command on a 32-sphere fixture (unit: seconds, so the sanitizer build runs it too).
set(GRANPACK_CLI_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/cli)
granpack_add_command_test(NAME paper_small_preset LABEL e2e TIMEOUT 900
  COMMAND bash ${GRANPACK_CLI_TESTS}/paper_preset.sh $<TARGET_FILE:granpack>)
granpack_add_command_test(NAME paper_sizes LABEL e2e TIMEOUT 600
  COMMAND bash ${GRANPACK_CLI_TESTS}/paper_sizes.sh $<TARGET_FILE:granpack>)
# granpack paper --mechanics: the cycle of A at n = 108 and its report.
granpack_add_command_test(NAME paper_mechanics LABEL e2e TIMEOUT 300
  COMMAND bash ${GRANPACK_CLI_TESTS}/paper_mechanics.sh $<TARGET_FILE:granpack>)
# `granpack paper` over 3 MPI ranks (only when CMake found MPI).
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  granpack_add_command_test(NAME paper_mpi LABEL e2e TIMEOUT 120
    COMMAND bash ${GRANPACK_CLI_TESTS}/paper_mpi.sh $<TARGET_FILE:granpack> ${MPIEXEC_EXECUTABLE})
endif()
# Same bits as before for the shipped recipes at n = 500 (digests of one build configuration:
# a -march=native build computes other bits, so the guard is only registered without it).
if(NOT GRANPACK_NATIVE)
  granpack_add_command_test(NAME recipes_same_bits LABEL golden TIMEOUT 600
    COMMAND bash ${GRANPACK_CLI_TESTS}/digest.sh $<TARGET_FILE:granpack>)
  # The same digests with the scalar code everywhere (GRANPACK_KERNEL=scalar: the contact law,
  # pass 1, drift and kick one sphere or pair at a time), so the vector paths are checked
  # against the scalar ones on whole runs, not only on the cases of the unit tests.
  granpack_add_command_test(NAME recipes_same_bits_scalar LABEL golden TIMEOUT 600
    COMMAND bash ${GRANPACK_CLI_TESTS}/digest.sh $<TARGET_FILE:granpack>
    ENVIRONMENT GRANPACK_KERNEL=scalar)
endif()
granpack_add_command_test(NAME moduli_cli LABEL unit TIMEOUT 120
  COMMAND bash ${GRANPACK_CLI_TESTS}/moduli.sh $<TARGET_FILE:granpack> ${CMAKE_SOURCE_DIR})
# granpack sensitivity: D at n = 108, mu and zeta varied, paired rows, reuse.
granpack_add_command_test(NAME sensitivity_cli LABEL e2e TIMEOUT 300
  COMMAND bash ${GRANPACK_CLI_TESTS}/sensitivity.sh $<TARGET_FILE:granpack>)
