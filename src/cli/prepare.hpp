#pragma once
// cli/ owns the granpack command line: argument parsing, progress display, summaries and exit
// codes. It may call every other layer.
#include "geometry/packing.hpp"
#include "protocol/recipe.hpp"

#include <string>

namespace granpack::cli {

struct PrepareOptions {
    std::string from; ///< source packing file for recipes with a source ("": make it)
    double checkpoint_s = 60.0;
    bool fresh = false;         ///< ignore an existing checkpoint
    bool replace_stale = false; ///< a checkpoint made with other parameters is started over
    bool quiet = false;         ///< no progress line
    bool shared_screen = false; ///< several samples at once: whole lines every 30 s, no \r
    std::string label;          ///< shown before the progress line (e.g. "A s1")
};

/// Prepare `recipe` with `params` into `out` (HDF5), resuming from `out`.checkpoint.h5 when
/// it exists. A recipe with a source starts from options.from, or from the source state
/// prepared first into `out` with suffix ".source-STATE.h5" (reused if already there).
/// Returns the finished packing.
Packing prepare_to_file(const protocol::Recipe& recipe, const protocol::RecipeParams& params,
                        const std::string& out, const PrepareOptions& options);

/// Parameters for preparing a source state for a run with `params`: the source recipe's own
/// material and loading, the run-wide settings (n, seed, time step, threads...) of `params`.
protocol::RecipeParams source_params(const protocol::Recipe& source,
                                     const protocol::RecipeParams& params);

} // namespace granpack::cli
