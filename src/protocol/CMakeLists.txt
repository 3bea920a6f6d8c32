file(GLOB GRANPACK_RECIPE_FILES ${CMAKE_SOURCE_DIR}/recipes/*.toml)
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/builtin_recipes.cpp)
add_custom_command(
  OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DRECIPES_DIR=${CMAKE_SOURCE_DIR}/recipes -DOUT=${embedded}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_recipes.cmake
  DEPENDS ${GRANPACK_RECIPE_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_recipes.cmake
  COMMENT "Embedding recipes/*.toml")
add_library(granpack_protocol STATIC recipe.cpp divalent_test.cpp treatment2.cpp ${embedded})
target_link_libraries(granpack_protocol PUBLIC granpack_md granpack_edmd granpack_rigidity nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::TOMLPP)
