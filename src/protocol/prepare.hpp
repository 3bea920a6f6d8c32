#pragma once
// protocol/ owns the assembling procedures of MODEL.md section 6. It never calls io/: the
// files of a preparation are read and written through the caller's PackingFiles.
#include "geometry/packing.hpp"
#include "protocol/recipe.hpp"

#include <functional>
#include <string>

namespace granpack::protocol {

/// How a preparation reads and writes packing files (io::read_packing and io::write_packing
/// for the command line, the study and Python). `read` throws std::runtime_error naming the
/// file for a file it cannot use; `write` leaves either the whole file or none at the path.
struct PackingFiles {
    std::function<Packing(const std::string& path)> read;
    std::function<void(const std::string& path, const Packing& p)> write;
};

struct PrepareOptions {
    std::string from; ///< source packing file for recipes with a source ("": make it)
    double checkpoint_s = 60.0;
    bool fresh = false;         ///< ignore an existing checkpoint
    bool replace_stale = false; ///< a checkpoint made with other parameters is started over
    std::string label;          ///< before progress lines and notes (e.g. "A s1")
};

/// The checkpoint of a preparation into `out`: `out`.checkpoint.h5.
std::string checkpoint_file(const std::string& out);
/// Where a preparation into `out` puts the source state it makes: `out` with suffix
/// ".source-STATE.h5" beside it.
std::string source_file(const std::string& out, const std::string& state);

/// Parameters for preparing a source state for a run with `params`: the source recipe's own
/// material and loading, the run-wide settings (n, seed, time step, threads...) of `params`
/// (the parameters marked carried in parameters.def).
RecipeParams source_params(const Recipe& source, const RecipeParams& params);

/// Prepare `recipe` with `params` into `out`, resuming from checkpoint_file(out) when it
/// exists and was made with the same parameters (a resumed run ends bit for bit where the
/// uninterrupted one would). A recipe with a source starts from options.from, or from the
/// source state prepared first (by this function, with source_params) into source_file(out),
/// reused when it is already there. Checkpoints every options.checkpoint_s of wall time and at
/// every stage end; the checkpoint is removed once `out` is written. hooks.progress and
/// hooks.note report (prefixed with options.label); hooks.checkpoint is not used. Throws
/// RecipeError for an unusable checkpoint or source (naming the file and what to do), BlowUp
/// for a run that diverged (saying which checkpoint is kept). Returns the finished packing.
Packing prepare(const Recipe& recipe, const RecipeParams& params, const std::string& out,
                const PrepareOptions& options, const PackingFiles& files, const Hooks& hooks);

} // namespace granpack::protocol
