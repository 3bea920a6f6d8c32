#pragma once
// cli/ owns the granpack command line: argument parsing, progress display, summaries and exit
// codes. It may call every other layer.
#include "protocol/recipe.hpp"

#include <string>

namespace granpack::cli {

/// One-line progress display on stderr: redrawn in place on a terminal, one line every
/// `interval_s` seconds otherwise (logs stay readable).
class ProgressLine {
  public:
    /// On a terminal the line is redrawn in place (at most 5 times a second); otherwise, or
    /// with `lines` (several progress sources on one screen), a whole line every interval_s.
    explicit ProgressLine(double interval_s = 10.0, bool lines = false);
    ~ProgressLine() {
        try {
            finish();
        } catch (...) { // a closed stderr must not end the program from a destructor
        }
    }
    ProgressLine(const ProgressLine&) = delete;
    ProgressLine& operator=(const ProgressLine&) = delete;
    void operator()(const protocol::Progress& p);
    void finish();

  private:
    bool tty_;
    double interval_s_;
    double last_ = -1e9;
    std::string stage_; ///< of the last line drawn
    bool drawn_ = false;
};

std::string format_duration(double seconds);

} // namespace granpack::cli
