#pragma once
// protocol/ owns the assembling procedures of MODEL.md section 6: recipes made of stages that
// transform a Packing. It may call geometry/, md/, edmd/ and analysis/, never io/.
#include <string>
#include <vector>

namespace granpack::protocol {

/// A recipe shipped in recipes/*.toml, compiled into the library so that the binary works
/// wherever it is installed.
struct BuiltinRecipe {
    std::string name; ///< the state, as in the recipe's `name`
    std::string file; ///< file name without extension
    std::string text; ///< the TOML text
};

const std::vector<BuiltinRecipe>& builtin_recipes();

} // namespace granpack::protocol
