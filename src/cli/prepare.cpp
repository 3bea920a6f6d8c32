#include "cli/prepare.hpp"

#include "cli/progress.hpp"
#include "io/packing_file.hpp"

#include <fmt/core.h>

#include <memory>

namespace granpack::cli {

protocol::Hooks display_hooks(const Display& display) {
    protocol::Hooks hooks;
    if (display.quiet) return hooks;
    auto bar =
        std::make_shared<ProgressLine>(display.shared_screen ? 30.0 : 10.0, display.shared_screen);
    hooks.progress = [bar](const protocol::Progress& pr) { (*bar)(pr); };
    hooks.note = [bar](const std::string& s) {
        bar->finish();
        fmt::print(stderr, "{}\n", s);
    };
    return hooks;
}

Packing prepare_to_file(const protocol::Recipe& recipe, const protocol::RecipeParams& params,
                        const std::string& out, const protocol::PrepareOptions& options,
                        const Display& display) {
    return protocol::prepare(recipe, params, out, options, {io::read_packing, io::write_packing},
                             display_hooks(display));
}

} // namespace granpack::cli
