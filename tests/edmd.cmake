# Event-driven hard-sphere tests (MODEL.md section 5): analytic two-sphere collisions, conservation
# over 10^6 collisions, LS growth and jamming, melting the FCC start.
granpack_add_test(test_edmd ${CMAKE_CURRENT_SOURCE_DIR}/test_edmd.cpp LIBS granpack_edmd)
