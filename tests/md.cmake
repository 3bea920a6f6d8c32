# The energy-conservation run is long MD: slow under ASan.
granpack_add_test(test_md ${CMAKE_CURRENT_SOURCE_DIR}/test_md.cpp
                  LIBS granpack_protocol granpack_io granpack_analysis
                  SLOW Dynamics.EnergyAndMomentumConservedInFixedCell)
# Run-health checks: blow-ups stopped with a message (md/health, geometry/state_check).
granpack_add_test(test_health ${CMAKE_CURRENT_SOURCE_DIR}/test_health.cpp
                  LIBS granpack_protocol granpack_md granpack_geometry)
granpack_add_test(test_md_threads ${CMAKE_CURRENT_SOURCE_DIR}/test_md_threads.cpp
                  LIBS granpack_md)
# The relaxation loop and the cell control of the engine seam (md/relax, md/dynamics).
granpack_add_test(test_relax ${CMAKE_CURRENT_SOURCE_DIR}/test_relax.cpp LIBS granpack_md)
