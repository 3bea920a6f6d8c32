#include "cli/prepare.hpp"

#include "geometry/state_check.hpp"

#include "cli/commands.hpp"
#include "cli/progress.hpp"
#include "io/packing_file.hpp"
#include "protocol/state_name.hpp"

#include <fmt/core.h>

#include <filesystem>

namespace granpack::cli {

protocol::RecipeParams source_params(const protocol::Recipe& source,
                                     const protocol::RecipeParams& params) {
    protocol::RecipeParams q = source.params();
    for (const auto& d : protocol::parameter_table())
        if (d.carried) d.copy(params, q);
    return q;
}

namespace {

std::string source_file(const std::string& out, const std::string& state) {
    std::filesystem::path p(out);
    return (p.parent_path() /
            (p.stem().string() + ".source-" + protocol::state_file_stem(state) + ".h5"))
        .string();
}

} // namespace

Packing prepare_to_file(const protocol::Recipe& recipe, const protocol::RecipeParams& params,
                        const std::string& out, const PrepareOptions& options) {
    const std::string ckpt = out + ".checkpoint.h5";
    Packing p;
    bool resumed = false;
    if (!options.fresh && std::filesystem::exists(ckpt)) {
        try {
            p = io::read_packing(ckpt);
        } catch (const io::FileError& e) {
            throw UsageError(std::string("checkpoint: ") + e.what() +
                             " (use --fresh to ignore it)");
        }
        if (!protocol::same_parameters(p, params)) {
            if (!options.replace_stale)
                throw UsageError("checkpoint " + ckpt +
                                 " was made with other parameters; use --fresh to start over");
            fmt::print(stderr, "{}: {} was made with other parameters: starting over\n",
                       options.label, ckpt);
            p = Packing{};
        } else {
            resumed = true;
        }
    }
    if (resumed) {
        fmt::print(stderr, "{}resuming from {} (stage {} of {}, {} MD steps done)\n",
                   options.label.empty() ? "" : options.label + ": ", ckpt, p.progress.stage,
                   recipe.stages.size(), p.steps);
    }
    if (!resumed && !recipe.source.empty()) {
        std::string src = options.from;
        if (src.empty()) {
            src = source_file(out, recipe.source);
            if (!std::filesystem::exists(src)) {
                const protocol::Recipe sr = protocol::load_recipe(recipe.source);
                PrepareOptions so = options;
                so.from.clear();
                so.label = (options.label.empty() ? recipe.name : options.label) + " <- " + sr.name;
                fmt::print(stderr, "{}: preparing source state {} into {}\n", recipe.name, sr.name,
                           src);
                prepare_to_file(sr, source_params(sr, params), src, so);
            }
        }
        try {
            p = io::read_packing(src);
        } catch (const io::FileError& e) {
            throw UsageError(std::string("--from: ") + e.what());
        }
        if (p.progress.stage == 0 && p.steps == 0)
            throw UsageError("--from: " + src + " holds no prepared packing");
        p.progress = {};
    }
    if (!resumed) p.provenance.parameters = params.to_values();

    ProgressLine bar(options.shared_screen ? 30.0 : 10.0, options.shared_screen);
    protocol::Hooks hooks;
    if (!options.quiet)
        hooks.progress = [&](const protocol::Progress& pr) {
            protocol::Progress q = pr;
            if (!options.label.empty()) q.stage = options.label + " " + q.stage;
            bar(q);
        };
    hooks.note = [&](const std::string& s) {
        if (options.quiet) return;
        bar.finish();
        fmt::print(stderr, "{}{}\n", options.label.empty() ? "" : options.label + ": ", s);
    };
    hooks.checkpoint = [&](const Packing& q) { io::write_packing(ckpt, q); };
    hooks.checkpoint_interval_s = options.checkpoint_s;
    try {
        protocol::run_recipe(recipe, params, p, hooks);
    } catch (const BlowUp& e) {
        bar.finish();
        // The checkpoint holds the last state that passed the health checks: kept.
        throw BlowUp(std::string(e.what()) +
                     (std::filesystem::exists(ckpt)
                          ? "; the last checkpoint before it is kept in " + ckpt
                          : std::string("; no checkpoint had been written yet")) +
                     "; " + out + " was not written");
    }
    bar.finish();
    io::write_packing(out, p);
    std::filesystem::remove(ckpt);
    return p;
}

} // namespace granpack::cli
