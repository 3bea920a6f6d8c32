# rigidity/ owns the statics of the contact network (MODEL.md section 7, "Rigidity and stiffness"):
# rigidity matrix, ranks by SuiteSparseQR, mechanisms, stiffness matrices, CHOLMOD stability.
find_library(GRANPACK_SPQR_LIBRARY spqr REQUIRED)
find_library(GRANPACK_CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(GRANPACK_SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
find_path(GRANPACK_SUITESPARSE_INCLUDE_DIR SuiteSparseQR.hpp PATH_SUFFIXES suitesparse REQUIRED)

add_library(granpack_rigidity STATIC framework.cpp suitesparse.cpp mechanisms.cpp stiffness.cpp
                                     rigidity.cpp networks.cpp moduli.cpp)
target_include_directories(granpack_rigidity SYSTEM PUBLIC ${GRANPACK_SUITESPARSE_INCLUDE_DIR})
target_link_libraries(granpack_rigidity
  PUBLIC granpack_analysis granpack_geometry granpack_contact nlohmann_json::nlohmann_json
  PRIVATE ${GRANPACK_SPQR_LIBRARY} ${GRANPACK_CHOLMOD_LIBRARY} ${GRANPACK_SUITESPARSECONFIG_LIBRARY})
