#pragma once
// The documentation generated from the code: docs/PARAMETERS.md from src/protocol/parameters.def
// and docs/STAGES.md from src/protocol/stages/*.cpp. The Docs.* tests of test_recipe compare the
// files with these texts; regen_docs (scripts/regen_docs.sh) writes them.
#include "protocol/parameters.hpp"
#include "protocol/stage.hpp"

#include <string>
#include <vector>

namespace granpack::test {

struct GeneratedDoc {
    std::string name; ///< file name under docs/
    std::string text; ///< its whole content
};

/// The command that rewrites the generated documentation (named by the failing tests).
inline constexpr const char* kRegenDocsCommand = "bash scripts/regen_docs.sh";

inline GeneratedDoc parameters_doc() {
    return {"PARAMETERS.md",
            "# Run parameters\n\n"
            "Generated from `src/protocol/parameters.def` (the test "
            "`Docs.ParametersTableIsGenerated` checks this file against it; `" +
                std::string(kRegenDocsCommand) +
                "` rewrites it). A recipe's `[parameters]` table, the options of `granpack "
                "prepare` and the keywords of the Python `run_recipe`, `equilibrate` and "
                "`recipe_defaults` are these. Accepted values are intervals; a closed end at inf "
                "accepts inf itself (written `\"inf\"` in a recipe, `inf` on the command line). A "
                "stage may override the parameters of the scopes it lists (docs/STAGES.md); "
                "giving `P_kPa` without `kappa` resets `kappa` to the glass value at the new "
                "pressure. Parameters carried to a source are the run-wide numerics that a "
                "source state prepared for this run (C's A, B's D) takes from the run; the "
                "source keeps its own material and loading.\n\n" +
                protocol::parameters_markdown()};
}

inline GeneratedDoc stages_doc() {
    return {"STAGES.md",
            "# Stage kinds\n\n"
            "Generated from `src/protocol/stages/*.cpp` (the test `Docs.StagesTableIsGenerated` "
            "checks this file against them; `" +
                std::string(kRegenDocsCommand) +
                "` rewrites it). A recipe is a list of `[[stage]]` tables, each with its `kind` "
                "and the fields below; all fields are reals. Adding a stage kind is adding one "
                "file `src/protocol/stages/KIND.cpp`.\n\n" +
                protocol::stages_markdown()};
}

inline std::vector<GeneratedDoc> generated_docs() {
    return {parameters_doc(), stages_doc()};
}

} // namespace granpack::test
