#include "cli/progress.hpp"

#include <fmt/core.h>

#include <cstdio>
#include <unistd.h>

namespace granpack::cli {

std::string format_duration(double s) {
    // A log-linear extrapolation early in a compression can promise centuries: say "?".
    if (s < 0 || s > 7 * 86400.0) return "?";
    const long t = static_cast<long>(s + 0.5);
    if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, static_cast<int>((t % 3600) / 60));
    if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, static_cast<int>(t % 60));
    return fmt::format("{}s", t);
}

ProgressLine::ProgressLine(double interval_s, bool lines)
    : tty_(!lines && isatty(fileno(stderr))), interval_s_(interval_s) {}

void ProgressLine::operator()(const protocol::Progress& p) {
    const double min_gap = tty_ ? 0.2 : interval_s_;
    // A new run (the next stage, or a recipe after its source) starts its clock again.
    if (p.elapsed_s < last_ || p.stage != stage_) last_ = -1e9;
    stage_ = p.stage;
    if (p.elapsed_s - last_ < min_gap) return;
    last_ = p.elapsed_s;
    const std::string line = fmt::format(
        "{} t={:.1f} steps={} Phi={:.5f} stress_err={:.2e} KE/n={:.2e} Fmax={:.2e}{} elapsed {} "
        "ETA {}",
        p.stage, p.time, p.steps, p.phi, p.stress_error, p.kinetic, p.max_force,
        p.probing ? " [probe v=0]" : "", format_duration(p.elapsed_s), format_duration(p.eta_s));
    if (tty_) {
        fmt::print(stderr, "\r{:<110}", line);
        drawn_ = true;
    } else {
        fmt::print(stderr, "{}\n", line);
    }
    std::fflush(stderr);
}

void ProgressLine::finish() {
    if (tty_ && drawn_) fmt::print(stderr, "\n");
    drawn_ = false;
}

} // namespace granpack::cli
