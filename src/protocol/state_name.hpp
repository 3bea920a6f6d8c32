#pragma once
// protocol/ owns the assembling procedures of MODEL.md section 6 as recipes of stages, and the
// names of the states they make. It may call every layer below it (never io/).
#include <string>

namespace granpack::protocol {

/// The stem of file and directory names for a state: its name with each ' spelled p (A' ->
/// "Ap"), so that paths need no quoting in a shell. The one spelling of this rule: granpack
/// paper's DIR/<stem>/ and the source files of prepare (FILE.source-<stem>.h5) use it, and
/// scripts/paper_report.py finds the directories through the "state" of each sample.
inline std::string state_file_stem(const std::string& state) {
    std::string s = state;
    for (char& c : s)
        if (c == '\'') c = 'p';
    return s;
}

} // namespace granpack::protocol
