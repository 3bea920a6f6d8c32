# contact/ owns the contact law, the contacts a packing's overlaps imply and the stress of
# contact forces. It calls only geometry/.
add_library(granpack_contact STATIC overlaps.cpp stress.cpp)
target_link_libraries(granpack_contact PUBLIC granpack_geometry)
