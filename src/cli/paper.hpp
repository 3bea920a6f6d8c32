#pragma once
// cli/ owns the granpack command line: argument parsing, progress display, summaries and exit
// codes. It may call every other layer.
#include "study/study.hpp"

#include <CLI/CLI.hpp>

#include <optional>

namespace granpack::cli {

/// `granpack paper`: every sample of every state (and of every extra size of `--sizes`), the
/// whole analysis, results.json and the report. The options and how one sample is
/// prepared and analysed are here; the scheduling (threads, MPI ranks, reuse), results.json and
/// the report are study/'s (study::run_study, study::write_results, study::write_report).
void add_paper(CLI::App& app);
std::optional<int> run_paper();

/// How a study (paper, sensitivity) makes and analyses one sample: as `granpack prepare` does
/// (resuming from its checkpoint, replacing a stale one), then `granpack analyze --curves`, with
/// treatment II (`--treatment I,II,III`) when `treatment_II` and the rigidity analysis when
/// `rigidity`. The analysis runs on `threads` OpenMP threads, as the sample's preparation does.
study::SampleWork sample_work(bool rigidity, bool treatment_II, int threads);

} // namespace granpack::cli
