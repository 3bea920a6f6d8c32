#pragma once
// io/ owns files: the HDF5 packing file (docs/FORMAT.md) and the exchange formats of
// docs/IMPORT_EXPORT.md, and finds the files granpack ships (scripts/, data/). It may call
// geometry/, and analysis/ for contacts rebuilt from overlaps and the per-sphere fields of .vtu.
#include <filesystem>
#include <string>
#include <vector>

namespace granpack::io {

/// A file granpack ships, named by its path in the source tree ("scripts/plot.py",
/// "scripts/paper_report.py", "data/paper_targets.json"). Looked for, in this order, at
/// $`env_override` when that variable is named and set, at PREFIX/share/granpack/<file name>
/// beside an installed binary (PREFIX/bin/granpack), and in the source tree this binary was
/// built from. Throws FileError listing the places looked at.
std::filesystem::path shipped_file(const std::string& relative, const char* env_override = nullptr);

/// The interpreter for shipped Python scripts: `given`, else $GRANPACK_PYTHON, else
/// /usr/bin/python3 when it exists (Debian's, with numpy and matplotlib), else python3 on PATH.
std::string python_interpreter(const std::string& given = "");

/// Run argv[0] (looked up in PATH, no shell: paths need no quoting) and wait for it; returns
/// its exit status, 128 when a signal ended it. Throws std::runtime_error when it cannot start.
int run_program(const std::vector<std::string>& argv);

} // namespace granpack::io
