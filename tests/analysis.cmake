# Analysis layer tests (MODEL.md section 7): bond order on lattices, rattlers, motifs, forces,
# g(r), z(h), the JSON report.
granpack_add_test(test_analysis test_analysis_order.cpp test_analysis_network.cpp
                  test_analysis_structure.cpp test_analysis_report.cpp
                  LIBS granpack_analysis)
