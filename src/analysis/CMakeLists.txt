add_library(granpack_analysis STATIC backbone.cpp pairs.cpp bond_order.cpp coordination.cpp
                                     forces.cpp structure.cpp motifs.cpp
                                     report.cpp treatment2.cpp)
# md/ for its one stress routine (SPEC section 3) and, for treatment II, the dynamics.
target_link_libraries(granpack_analysis PUBLIC granpack_geometry granpack_contact granpack_md
                                               nlohmann_json::nlohmann_json fmt::fmt)
