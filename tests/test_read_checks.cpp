// io/ entry checks: every reader refuses what later layers cannot survive or would report as
// if it were physics, with a message naming the file, the field and the reason. The HDF5 cases are
// forged with the C API from a valid file.
#include "geometry/lattice.hpp"
#include "geometry/renumber.hpp"
#include "io/formats.hpp"
#include "io/lammps_dump.hpp"
#include "io/packing_file.hpp"

#include "fixtures.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <vector>

#include <unistd.h>

using namespace granpack;
namespace fs = std::filesystem;

namespace {

std::string tmp(const std::string& name) {
    static const fs::path d = test::scratch_dir("read_checks");
    return (d / name).string();
}

/// 32 spheres on an fcc lattice at Phi = 0.5, with a few stored contacts.
Packing small() {
    Packing p = fcc_lattice(2, 0.5, 0.0, 1);
    p.v.assign(p.size(), Vec3::Zero());
    p.omega.assign(p.size(), Vec3::Zero());
    ContactState c;
    c.i = 0;
    c.j = 1;
    c.N = 1.0;
    c.n = Vec3(1.0, 0.0, 0.0);
    p.contacts.push_back(c);
    return p;
}

/// The message of the FileError that reading `path` throws ("" when nothing is thrown).
std::string error_of(const std::string& path) {
    try {
        (void)io::read_any(path);
    } catch (const io::FileError& e) {
        return e.what();
    }
    return "";
}

void expect_error(const std::string& path, std::initializer_list<const char*> parts) {
    const std::string e = error_of(path);
    ASSERT_FALSE(e.empty()) << path << " was read without an error";
    EXPECT_NE(e.find(path), std::string::npos) << e;
    for (const char* s : parts)
        EXPECT_NE(e.find(s), std::string::npos) << "'" << s << "' not in: " << e;
}

/// A valid packing file `name`, then `edit` applied to it through the HDF5 C API.
std::string forged(const std::string& name, const std::function<void(hid_t)>& edit,
                   const Packing& p = small()) {
    const std::string path = tmp(name);
    io::write_packing(path, p);
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    EXPECT_GE(f, 0);
    edit(f);
    H5Fclose(f);
    return path;
}

/// Replace attribute `name` of object `obj` by one of type `type` and shape `dims` (empty:
/// scalar) filled with `value`.
void replace_attr(hid_t f, const char* obj, const char* name, hid_t type, std::vector<hsize_t> dims,
                  double value) {
    H5Adelete_by_name(f, obj, name, H5P_DEFAULT);
    const hid_t space = dims.empty()
                            ? H5Screate(H5S_SCALAR)
                            : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    hsize_t count = 1;
    for (hsize_t d : dims)
        count *= d;
    std::vector<double> data(count, value);
    const hid_t a =
        H5Acreate_by_name(f, obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_DOUBLE, data.data());
    H5Aclose(a);
    H5Sclose(space);
}

/// Replace dataset `name` by one of type `type` and shape `dims` filled with `value`.
void replace_dataset(hid_t f, const char* name, hid_t type, std::vector<hsize_t> dims,
                     double value) {
    H5Ldelete(f, name, H5P_DEFAULT);
    const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    hsize_t count = 1;
    for (hsize_t d : dims)
        count *= d;
    std::vector<double> data(count, value);
    const hid_t d = H5Dcreate2(f, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (count) H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
    H5Dclose(d);
    H5Sclose(space);
}

/// Overwrite one value of a double dataset in place.
void set_value(hid_t f, const char* name, std::size_t index, double value) {
    const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    const hid_t space = H5Dget_space(d);
    std::vector<double> all(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, all.data());
    all.at(index) = value;
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, all.data());
    H5Sclose(space);
    H5Dclose(d);
}

const double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::numeric_limits<double>::quiet_NaN();

} // namespace

TEST(ReadChecks, ValidFileStillReadsBitForBit) {
    const Packing p = small();
    const std::string path = tmp("valid.h5");
    io::write_packing(path, p);
    const Packing q = io::read_packing(path);
    ASSERT_EQ(q.size(), p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
        EXPECT_EQ((q.r[i] - p.r[i]).norm(), 0.0);
}

// Defect 1: an attribute stored as an array was read into one scalar (stack overflow).
TEST(ReadChecks, ArrayAttributeIsRefused) {
    expect_error(forged("kappa_array.h5",
                        [](hid_t f) {
                            replace_attr(f, "material", "kappa", H5T_NATIVE_DOUBLE, {1000}, 1.0);
                        }),
                 {"material@kappa", "1000 values", "single value"});
    expect_error(
        forged("time_array.h5",
               [](hid_t f) { replace_attr(f, "/", "time", H5T_NATIVE_DOUBLE, {8000}, 0); }),
        {"@time", "8000 values"});
    expect_error(forged("steps_array.h5",
                        [](hid_t f) {
                            replace_attr(f, "/", "steps", H5T_NATIVE_ULLONG, {2, 3}, 0);
                        }),
                 {"@steps", "6 values"});
}

// Defect 1: a dataset of rank > 2 overflowed dims[2] (extent read before the rank check).
TEST(ReadChecks, DatasetOfHigherRankIsRefused) {
    expect_error(
        forged("radius_rank3.h5",
               [](hid_t f) {
                   replace_dataset(f, "particles/radius", H5T_NATIVE_DOUBLE, {32, 1, 1}, 0.5);
               }),
        {"particles/radius", "rank 3"});
    expect_error(
        forged("position_rank4.h5",
               [](hid_t f) {
                   replace_dataset(f, "particles/position", H5T_NATIVE_DOUBLE, {32, 3, 2, 2}, 0.5);
               }),
        {"particles/position", "rank 4"});
    expect_error(
        forged("position_cols.h5",
               [](hid_t f) {
                   replace_dataset(f, "particles/position", H5T_NATIVE_DOUBLE, {32, 4}, 0.5);
               }),
        {"particles/position", "4 columns"});
    expect_error(
        forged("velocity_rows.h5",
               [](hid_t f) {
                   replace_dataset(f, "particles/velocity", H5T_NATIVE_DOUBLE, {31, 3}, 0.0);
               }),
        {"particles/velocity", "31 rows, expected 32"});
}

// Defect 7: integer fields stored as floats were truncated without a word.
TEST(ReadChecks, TangentialLawFlagsAreFlags) {
    // material@walton and the other variant flags are optional; present, they must be one
    // true or false, not a number or an array of them (an array read into one flag).
    expect_error(
        forged("walton_double.h5",
               [](hid_t f) { replace_attr(f, "material", "walton", H5T_NATIVE_DOUBLE, {}, 1.0); }),
        {"material@walton", "not a flag"});
    expect_error(forged("rotate_array.h5",
                        [](hid_t f) {
                            replace_attr(f, "material", "rotate_T", H5T_NATIVE_LLONG, {64}, 1.0);
                        }),
                 {"material@rotate_T", "64 values"});
    Packing p = small();
    p.material.coulomb_total = true;
    const std::string path = tmp("variant.h5");
    io::write_packing(path, p);
    const Packing q = io::read_packing(path);
    EXPECT_TRUE(q.material.coulomb_total);
    EXPECT_TRUE(q.material.walton);
    EXPECT_TRUE(q.material.rotate_T);
}

TEST(ReadChecks, IntegerFieldStoredAsFloatIsRefused) {
    expect_error(
        forged("steps_float.h5",
               [](hid_t f) { replace_attr(f, "/", "steps", H5T_NATIVE_DOUBLE, {}, 12.7); }),
        {"@steps", "floating-point"});
    expect_error(
        forged("stage_float.h5",
               [](hid_t f) { replace_attr(f, "progress", "stage", H5T_NATIVE_DOUBLE, {}, 1.5); }),
        {"progress@stage", "floating-point"});
    expect_error(forged("pairs_float.h5",
                        [](hid_t f) {
                            replace_dataset(f, "contacts/pairs", H5T_NATIVE_DOUBLE, {1, 2}, 0.6);
                        }),
                 {"contacts/pairs", "floating-point"});
    // a real field given as an integer is exact and still read
    const std::string ok = forged("kappa_int.h5", [](hid_t f) {
        replace_attr(f, "material", "kappa", H5T_NATIVE_LLONG, {}, 1000.0);
    });
    EXPECT_EQ(io::read_packing(ok).material.kappa, 1000.0);
}

// Defects 2 and 7: non-finite, impossible or empty packings in the HDF5 file.
TEST(ReadChecks, ImpossibleHdf5PackingIsRefused) {
    expect_error(forged("pos_nan.h5", [](hid_t f) { set_value(f, "particles/position", 7, kNaN); }),
                 {"particles/position", "sphere 2", "not finite"});
    expect_error(forged("pos_inf.h5", [](hid_t f) { set_value(f, "particles/position", 0, kInf); }),
                 {"particles/position", "not finite"});
    expect_error(
        forged("pos_far.h5", [](hid_t f) { set_value(f, "particles/position", 4, 1e300); }),
        {"particles/position", "sphere 1", "outside the cell"});
    expect_error(forged("vel_nan.h5", [](hid_t f) { set_value(f, "particles/velocity", 4, kNaN); }),
                 {"particles/velocity", "sphere 1", "non-finite"});
    expect_error(forged("L_inf.h5", [](hid_t f) { set_value(f, "cell/L", 1, kInf); }),
                 {"cell/L", "not finite"});
    expect_error(forged("L_tiny.h5", [](hid_t f) { set_value(f, "cell/L", 0, 1e-300); }),
                 {"cell/L", "smaller than the largest diameter"});
    expect_error(forged("L_neg.h5", [](hid_t f) { set_value(f, "cell/L", 2, -3.0); }),
                 {"cell/L", "positive"});
    expect_error(forged("R_inf.h5", [](hid_t f) { set_value(f, "particles/radius", 3, kInf); }),
                 {"particles/radius", "not finite"});
    expect_error(forged("R_huge.h5", [](hid_t f) { set_value(f, "particles/radius", 3, 1e300); }),
                 {"cell/L", "largest diameter"});
    expect_error(forged("R_zero.h5", [](hid_t f) { set_value(f, "particles/radius", 3, 0.0); }),
                 {"particles/radius", "positive"});
    expect_error(
        forged("normal_nan.h5", [](hid_t f) { set_value(f, "contacts/normal_force", 0, kNaN); }),
        {"contacts/normal_force", "not finite"});
    expect_error(
        forged("kappa_inf.h5",
               [](hid_t f) { replace_attr(f, "material", "kappa", H5T_NATIVE_DOUBLE, {}, kInf); }),
        {"material@kappa"});
    Packing empty;
    empty.cell.L = Vec3(2.0, 2.0, 2.0);
    expect_error(forged(
                     "empty.h5", [](hid_t) {}, empty),
                 {"n = 0"});
}

TEST(ReadChecks, SphereIdsReadBackAndBadOnesAreRefused) {
    Packing p = small();
    std::vector<int> order(p.size());
    for (std::size_t k = 0; k < order.size(); ++k)
        order[k] = static_cast<int>(order.size() - 1 - k);
    renumber(p, order);
    const std::string good = tmp("ids.h5");
    io::write_packing(good, p);
    EXPECT_EQ(io::read_packing(good).id, p.id);
    expect_error(forged(
                     "id_twice.h5",
                     [](hid_t f) { replace_dataset(f, "particles/id", H5T_NATIVE_INT64, {32}, 7); },
                     p),
                 {"particles/id", "id 7 is given to two spheres"});
    expect_error(forged(
                     "id_zero.h5", [](hid_t f) { set_value(f, "particles/id", 5, 0.0); }, p),
                 {"particles/id", "sphere 5", "not positive"});
    expect_error(forged(
                     "id_short.h5",
                     [](hid_t f) { replace_dataset(f, "particles/id", H5T_NATIVE_INT64, {31}, 1); },
                     p),
                 {"particles/id", "31 rows, expected 32"});
    expect_error(
        forged(
            "id_float.h5",
            [](hid_t f) { replace_dataset(f, "particles/id", H5T_NATIVE_DOUBLE, {32}, 1); }, p),
        {"particles/id", "floating-point"});
}

// Defect 2: the dump reader is the one text reader that must also refuse NaN and inf.
TEST(ReadChecks, ImpossibleDumpIsRefused) {
    const std::string head = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\n"
                             "ITEM: BOX BOUNDS pp pp pp\n0 4\n0 4\n0 4\n"
                             "ITEM: ATOMS id type x y z radius\n";
    test::write_file(tmp("nan.dump"), head + "1 1 nan 1 1 0.5\n2 1 2 2 2 0.5\n");
    expect_error(tmp("nan.dump"), {"nan.dump:10", "position", "not finite"});
    test::write_file(tmp("inf.dump"), head + "1 1 1 1 1 0.5\n2 1 2 -inf 2 0.5\n");
    expect_error(tmp("inf.dump"), {"inf.dump:11", "position", "not finite"});
    test::write_file(tmp("dup.dump"), head + "1 1 1 1 1 0.5\n1 1 2 2 2 0.5\n");
    expect_error(tmp("dup.dump"), {"dup.dump:11", "atom id 1 appears twice"});
    test::write_file(tmp("far.dump"), head + "1 1 1e300 1 1 0.5\n2 1 2 2 2 0.5\n");
    expect_error(tmp("far.dump"), {"far.dump:10", "position x", "outside"});
    test::write_file(tmp("rinf.dump"), head + "1 1 1 1 1 inf\n2 1 2 2 2 0.5\n");
    expect_error(tmp("rinf.dump"), {"rinf.dump:10", "radius", "not finite"});
    test::write_file(tmp("rhuge.dump"), head + "1 1 1 1 1 1e300\n2 1 2 2 2 0.5\n");
    expect_error(tmp("rhuge.dump"), {"cell/L", "largest diameter"});
    test::write_file(tmp("zero.dump"), "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n0\n"
                                       "ITEM: BOX BOUNDS pp pp pp\n0 4\n0 4\n0 4\n"
                                       "ITEM: ATOMS id type x y z radius\n");
    expect_error(tmp("zero.dump"), {"no atoms"});
    test::write_file(tmp("tinybox.dump"), "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n"
                                          "ITEM: BOX BOUNDS pp pp pp\n0 1e-300\n0 4\n0 4\n"
                                          "ITEM: ATOMS id type x y z radius\n1 1 0 1 1 0.5\n");
    expect_error(tmp("tinybox.dump"), {"cell/L", "largest diameter"});
}

// The data and xyz readers refuse a coordinate no periodic image explains, and n = 0.
TEST(ReadChecks, FarCoordinatesAndEmptyTextFilesAreRefused) {
    test::write_file(tmp("far.data"), "title\n\n2 atoms\n1 atom types\n0 4 xlo xhi\n0 4 ylo yhi\n"
                                      "0 4 zlo zhi\n\nAtoms # sphere\n\n1 1 1 1.9 1 1 1\n"
                                      "2 1 1 1.9 2 1e300 2\n");
    expect_error(tmp("far.data"), {"far.data:12", "y = 1e+300", "outside"});
    test::write_file(tmp("far.xyz"),
                     "1\nLattice=\"4 0 0 0 4 0 0 0 4\" Properties=pos:R:3:radius:R:1\n"
                     "1 -1e299 1 0.5\n");
    expect_error(tmp("far.xyz"), {"far.xyz:3", "position y", "outside"});
    test::write_file(tmp("empty.xyz"),
                     "0\nLattice=\"4 0 0 0 4 0 0 0 4\" Properties=pos:R:3:radius:R:1\n");
    expect_error(tmp("empty.xyz"), {"n = 0"});
    test::write_file(tmp("empty.data"), "title\n\n0 atoms\n1 atom types\n0 4 xlo xhi\n0 4 ylo yhi\n"
                                        "0 4 zlo zhi\n\nAtoms # sphere\n\n");
    expect_error(tmp("empty.data"), {"n = 0"});
    // an unwrapped coordinate a few images away is still a periodic image
    test::write_file(
        tmp("unwrapped.xyz"),
        "1\nLattice=\"4 0 0 0 4 0 0 0 4\" Properties=pos:R:3:radius:R:1\n13 -7 1 0.5\n");
    EXPECT_EQ(error_of(tmp("unwrapped.xyz")), "");
}

// Values that would reach undefined behaviour further on: a column count summed into an int,
// a header count cast from 1e300, a cell so dilute that the neighbour bins overflow.
TEST(ReadChecks, CountsAndDiluteCellsAreBounded) {
    test::write_file(tmp("cols.xyz"),
                     "1\nLattice=\"4 0 0 0 4 0 0 0 4\" "
                     "Properties=pos:R:3:radius:R:1:junk:R:1099511627776\n1 1 1 0.5\n");
    expect_error(tmp("cols.xyz"), {"cols.xyz:2", "junk", "too many"});
    test::write_file(tmp("steps.data"),
                     "title; granpack: steps=1e300\n\n1 atoms\n1 atom types\n"
                     "0 4 xlo xhi\n0 4 ylo yhi\n0 4 zlo zhi\n\nAtoms # sphere\n\n"
                     "1 1 1 1.9 1 1 1\n");
    expect_error(tmp("steps.data"), {"steps.data", "steps", "not a count"});
    test::write_file(tmp("dilute.xyz"), "1\nLattice=\"1e5 0 0 0 1e5 0 0 0 1e5\" "
                                        "Properties=pos:R:3:radius:R:1\n1 1 1 0.5\n");
    expect_error(tmp("dilute.xyz"), {"cell/L", "too dilute"});
}

// Every input a fuzz target of fuzz/ once crashed on (tests/fuzz_regressions/<target>/) now
// reads cleanly or fails with a FileError.
TEST(ReadChecks, FuzzRegressionsGiveCleanErrors) {
    const fs::path root = fs::path(GRANPACK_SOURCE_DIR) / "tests" / "fuzz_regressions";
    int seen = 0;
    for (const auto& dir : fs::directory_iterator(root)) {
        const std::string target = dir.path().filename().string();
        for (const auto& f : fs::directory_iterator(dir.path())) {
            const std::string path = f.path().string();
            ++seen;
            try {
                if (target == "lammps_data")
                    (void)io::read_lammps_data(path);
                else if (target == "lammps_dump")
                    (void)io::read_lammps_dump_snapshot(path, {});
                else if (target == "xyz")
                    (void)io::read_xyz(path);
                else if (target == "packing_h5")
                    (void)io::read_packing(path);
                else
                    ADD_FAILURE() << "unknown fuzz target folder " << target;
            } catch (const io::FileError& e) {
                EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
            }
        }
    }
    EXPECT_GT(seen, 0);
}
