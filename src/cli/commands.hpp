#pragma once
// cli/ owns the granpack command line: argument parsing, progress display, summaries and exit
// codes. It may call every other layer.
#include "granpack/version.hpp"

#include <CLI/CLI.hpp>

#include <stdexcept>

namespace granpack::cli {

/// Bad arguments or unreadable input: printed as is, exit code 2.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

void add_prepare(CLI::App& app);
void add_analyze(CLI::App& app);
void add_divalent_test(CLI::App& app);
void add_bench(CLI::App& app);
/// Run the subcommand that was parsed; returns the exit code.
int run_selected(CLI::App& app);

} // namespace granpack::cli
