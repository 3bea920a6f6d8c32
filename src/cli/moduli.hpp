#pragma once
// cli/ owns the granpack command line: argument parsing, progress display, summaries and exit
// codes. It may call every other layer.
#include <CLI/CLI.hpp>

#include <optional>

namespace granpack::cli {

/// `granpack moduli FILE [--json] [--sliding] [--check-md]`: the static elastic tensor of an
/// equilibrated packing (rigidity::elastic_moduli) and its finite-strain MD check
/// (protocol::check_moduli_md); docs/ANALYSIS.md "Elastic moduli".
void add_moduli(CLI::App& app);
std::optional<int> run_moduli();

} // namespace granpack::cli
