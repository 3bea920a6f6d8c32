#pragma once
// cli/ owns the granpack command line: argument parsing, progress display, summaries and exit
// codes. It may call every other layer.
#include <CLI/CLI.hpp>

#include <optional>

namespace granpack::cli {

/// `granpack paper`: every sample of every state (and of every extra size of `--sizes`), the
/// whole analysis, results.json and the report (issue 6). The options and how one sample is
/// prepared and analysed are here; the scheduling (threads, MPI ranks, reuse), results.json and
/// the report are study/'s (study::run_study, study::write_results, study::write_report).
void add_paper(CLI::App& app);
std::optional<int> run_paper();

} // namespace granpack::cli
