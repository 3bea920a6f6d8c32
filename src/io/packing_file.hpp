#pragma once
// io/ owns files: the HDF5 packing file here (docs/FORMAT.md), the exchange formats in
// formats.hpp. It reads and writes Packings and never decides physics. It may call geometry/.
#include "geometry/packing.hpp"

#include <stdexcept>
#include <string>

namespace granpack::io {

/// A file that cannot be read: the message names the file, the field and the reason.
struct FileError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Write the packing to `path` through a temporary file renamed at the end, so an existing
/// file is never left half-written.
void write_packing(const std::string& path, const Packing& p);

/// Read a packing written by write_packing (format 2, or format 1 with its provenance in JSON
/// strings, converted to typed values); throws FileError naming file and field.
Packing read_packing(const std::string& path);

} // namespace granpack::io
