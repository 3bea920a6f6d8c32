#pragma once
// cli/ owns the granpack command line: argument parsing, progress display, summaries and exit
// codes. It may call every other layer.
#include <CLI/CLI.hpp>

#include <optional>

namespace granpack::cli {

/// `granpack paper`: every sample of every state (and of every extra size of `--sizes`), the
/// whole analysis, results.json and the report (issue 6). In threads (`--jobs`), or, built with
/// MPI and run under mpirun, over the ranks: rank 0 schedules and gathers, every rank prepares.
/// MPI is initialised (and finalised) only by run_paper, only for this command.
void add_paper(CLI::App& app);
std::optional<int> run_paper();

} // namespace granpack::cli
