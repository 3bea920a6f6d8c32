// fuzz/ drives the readers of io/ and protocol/ with mutated bytes (libFuzzer). It may call
// io/ and protocol/.
// Any input must give a packing that passed io::validate_packing or a FileError naming the
// file; any other exception, a crash or a sanitizer report is a defect.
#include "fuzz/input_file.hpp"
#include "io/formats.hpp"
#include "io/lammps_dump.hpp"
#include "io/packing_file.hpp"

using namespace granpack;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = fuzz::input_file(data, size, ".dump");
    try {
        (void)io::read_lammps_dump_snapshot(path, {});
    } catch (const io::FileError&) {
        // a clean refusal
    }
    return 0;
}
