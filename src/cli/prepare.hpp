#pragma once
// cli/ owns the granpack command line: argument parsing, progress display, summaries and exit
// codes. It may call every other layer.
#include "geometry/packing.hpp"
#include "protocol/prepare.hpp"

#include <string>

namespace granpack::cli {

/// How the command line shows a preparation.
struct Display {
    bool quiet = false;         ///< no progress line, no notes
    bool shared_screen = false; ///< several samples at once: whole lines every 30 s, no \r
};

/// Progress line and notes on stderr for protocol::prepare (one ProgressLine shared by the
/// hooks' copies; its line is finished before each note).
protocol::Hooks display_hooks(const Display& display);

/// protocol::prepare into `out` with the command line's files and display.
Packing prepare_to_file(const protocol::Recipe& recipe, const protocol::RecipeParams& params,
                        const std::string& out, const protocol::PrepareOptions& options,
                        const Display& display = {});

} // namespace granpack::cli
