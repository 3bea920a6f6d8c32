// protocol/ owns the assembling procedures of MODEL.md section 6: a preparation with its source
// chain, carried parameters, checkpoints and resume. Files go through the caller's hooks.
#include "protocol/prepare.hpp"

#include "geometry/state_check.hpp"
#include "protocol/state_name.hpp"

#include <filesystem>
#include <stdexcept>

namespace granpack::protocol {

std::string checkpoint_file(const std::string& out) {
    return out + ".checkpoint.h5";
}

std::string source_file(const std::string& out, const std::string& state) {
    const std::filesystem::path p(out);
    return (p.parent_path() / (p.stem().string() + ".source-" + state_file_stem(state) + ".h5"))
        .string();
}

RecipeParams source_params(const Recipe& source, const RecipeParams& params) {
    RecipeParams q = source.params();
    for (const auto& d : parameter_table())
        if (d.carried) d.copy(params, q);
    return q;
}

namespace {

/// The preparation of one recipe, its source made first by a recursive call (a chain of
/// sources ends at a recipe without one; `depth` refuses a cycle).
Packing prepare_chain(const Recipe& recipe, const RecipeParams& params, const std::string& out,
                      const PrepareOptions& options, const PackingFiles& files, const Hooks& hooks,
                      int depth) {
    if (depth > 32)
        throw RecipeError("recipe " + recipe.name +
                          ": its chain of source states is longer than 32 (a cycle?)");
    const std::string prefix = options.label.empty() ? "" : options.label + ": ";
    auto note = [&](const std::string& s) {
        if (hooks.note) hooks.note(prefix + s);
    };
    const std::string ckpt = checkpoint_file(out);
    Packing p;
    bool resumed = false;
    if (!options.fresh && std::filesystem::exists(ckpt)) {
        try {
            p = files.read(ckpt);
        } catch (const std::runtime_error& e) {
            throw RecipeError(std::string("checkpoint: ") + e.what() +
                              " (use --fresh, or resume=False, to ignore it)");
        }
        if (!same_parameters(p, params)) {
            if (!options.replace_stale)
                throw RecipeError("checkpoint " + ckpt +
                                  " was made with other parameters; use --fresh (resume=False) "
                                  "to start over");
            note(ckpt + " was made with other parameters: starting over");
            p = Packing{};
        } else {
            resumed = true;
            note("resuming from " + ckpt + " (stage " + std::to_string(p.progress.stage) + " of " +
                 std::to_string(recipe.stages.size()) + ", " + std::to_string(p.steps) +
                 " MD steps done)");
        }
    }
    if (!resumed && !recipe.source.empty()) {
        std::string src = options.from;
        if (src.empty()) {
            src = source_file(out, recipe.source);
            if (!std::filesystem::exists(src)) {
                const Recipe sr = load_recipe(recipe.source);
                PrepareOptions so = options;
                so.from.clear();
                so.label = (options.label.empty() ? recipe.name : options.label) + " <- " + sr.name;
                note("preparing source state " + sr.name + " into " + src);
                prepare_chain(sr, source_params(sr, params), src, so, files, hooks, depth + 1);
            }
        }
        try {
            p = files.read(src);
        } catch (const std::runtime_error& e) {
            throw RecipeError(std::string("--from: ") + e.what());
        }
        if (p.progress.stage == 0 && p.steps == 0)
            throw RecipeError("--from: " + src + " holds no prepared packing");
        p.progress = {};
    }
    if (!resumed) p.provenance.parameters = params.to_values();

    Hooks h;
    if (hooks.progress)
        h.progress = [&](const Progress& pr) {
            Progress q = pr;
            if (!options.label.empty()) q.stage = options.label + " " + q.stage;
            hooks.progress(q);
        };
    h.note = note;
    h.checkpoint = [&](const Packing& q) { files.write(ckpt, q); };
    h.checkpoint_interval_s = options.checkpoint_s;
    try {
        run_recipe(recipe, params, p, h);
    } catch (const BlowUp& e) {
        // The checkpoint holds the last state that passed the health checks: kept.
        throw BlowUp(std::string(e.what()) +
                     (std::filesystem::exists(ckpt)
                          ? "; the last checkpoint before it is kept in " + ckpt
                          : std::string("; no checkpoint had been written yet")) +
                     "; " + out + " was not written");
    }
    files.write(out, p);
    std::filesystem::remove(ckpt);
    return p;
}

} // namespace

Packing prepare(const Recipe& recipe, const RecipeParams& params, const std::string& out,
                const PrepareOptions& options, const PackingFiles& files, const Hooks& hooks) {
    if (!files.read || !files.write)
        throw std::invalid_argument("prepare: PackingFiles needs read and write");
    return prepare_chain(recipe, params, out, options, files, hooks, 0);
}

} // namespace granpack::protocol
