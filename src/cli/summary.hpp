#pragma once
// cli/ owns the granpack command line: argument parsing, progress display, summaries and exit
// codes. It may call every other layer.
#include "geometry/packing.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace granpack::cli {

/// Each MODEL.md section 4 criterion of the packing: value, threshold, met.
nlohmann::json equilibrium_json(const Packing& p);

/// A readable summary of an analysis report (analysis::analyze plus "equilibrium", and
/// "rigidity" when present).
std::string text_summary(const nlohmann::json& report);

} // namespace granpack::cli
