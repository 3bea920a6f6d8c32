# analysis/ only reads packings: geometry/ for the pair search and bond orientation, contact/
# for the contact law and the one stress routine (MODEL.md section 3). No md/: treatment II, which
# runs dynamics, is protocol/treatment2 and hands its result to analyze().
add_library(granpack_analysis STATIC backbone.cpp bond_order.cpp coordination.cpp
                                     forces.cpp structure.cpp motifs.cpp
                                     report.cpp treatment2.cpp)
target_link_libraries(granpack_analysis PUBLIC granpack_geometry granpack_contact OpenMP::OpenMP_CXX
                                               nlohmann_json::nlohmann_json fmt::fmt)
