// Tests of io/ LAMMPS dump import: columns, frames, units, Hertz contacts, error messages
// naming file, line and field, and a dump written by the Debian lammps binary itself.
#include "io/lammps_dump.hpp"

#include "contact/hertz_mindlin.hpp"

#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace granpack;
using namespace granpack::io;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
    return test::scratch_dir("lammps_dump") / name;
}

void write(const fs::path& f, const std::string& text) {
    test::write_file(f.string(), text);
}

std::string header(int natoms, const char* bounds = "pp pp pp", double L = 10.0, long step = 0) {
    std::ostringstream s;
    s << "ITEM: TIMESTEP\n"
      << step << "\nITEM: NUMBER OF ATOMS\n"
      << natoms << "\nITEM: BOX BOUNDS " << bounds << "\n";
    for (int a = 0; a < 3; ++a)
        s << "-1 " << (L - 1.0) << "\n";
    return s.str();
}

std::string error_of(const fs::path& f) {
    try {
        read_lammps_dump_snapshot(f.string());
    } catch (const FileError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(LammpsDump, ReadsLastFrameScalesAndBuildsHertzContacts) {
    // Two frames; ids out of order; diameter 2 (so the length unit is 2); spheres 7 and 3
    // overlap by 0.02 (0.01 a after scaling) across the periodic boundary in x.
    const fs::path f = scratch("two_frames.dump");
    write(f, header(3, "pp pp pp", 10.0, 100) +
                 "ITEM: ATOMS id type x y z radius\n3 1 0 0 0 1\n7 1 5 5 5 1\n5 1 2 2 2 1\n" +
                 header(3, "pp pp pp", 10.0, 200) +
                 "ITEM: ATOMS id type x y z radius\n7 1 -0.99 4 4 1\n3 1 7.03 4 4 1\n"
                 "5 1 3 7 1 1\n");
    ImportOptions opt;
    opt.kappa = 1e4;
    const LammpsDump imp = read_lammps_dump_snapshot(f.string(), opt);
    const Packing& p = imp.imported.packing;
    EXPECT_EQ(imp.timestep, 200);
    EXPECT_EQ(p.steps, 200u);
    EXPECT_FALSE(imp.imported.tangential_forces_known);
    EXPECT_DOUBLE_EQ(imp.length_unit, 2.0);
    ASSERT_EQ(p.size(), 3u);
    EXPECT_EQ(imp.ids, (std::vector<long>{3, 5, 7}));
    EXPECT_NEAR((p.cell.L - Vec3::Constant(5.0)).norm(), 0.0, 1e-14);
    for (double R : p.R)
        EXPECT_DOUBLE_EQ(R, 0.5);
    // Sphere id 5 at (3, 7, 1) -> ((3+1)/2, (7+1)/2, (1+1)/2) = (2, 4, 1) in units of a.
    EXPECT_NEAR((p.r[1] - Vec3(2, 4, 1)).norm(), 0.0, 1e-14);
    ASSERT_EQ(p.contacts.size(), 1u);
    const ContactState& c = p.contacts[0];
    EXPECT_EQ(c.i, 0);
    EXPECT_EQ(c.j, 2);
    EXPECT_NEAR(c.h, 0.01, 1e-12);
    // Hertz, monodisperse: N = (Et sqrt(a) / 3) h^(3/2), Et = kappa^1.5.
    EXPECT_NEAR(c.N, std::pow(1e4, 1.5) / 3.0 * std::pow(0.01, 1.5), 1e-9);
    // From id 3 (x = 4.015 a) to the image of id 7 (x = 0.005 a + L): along +x.
    EXPECT_NEAR((c.n - Vec3(1, 0, 0)).norm(), 0.0, 1e-12);
    EXPECT_EQ(c.T, Vec3::Zero());

    opt.frame = 0;
    const LammpsDump first = read_lammps_dump_snapshot(f.string(), opt);
    EXPECT_EQ(first.timestep, 100);
    EXPECT_TRUE(first.imported.packing.contacts.empty());
}

TEST(LammpsDump, DiameterAndScaledColumns) {
    const fs::path f = scratch("scaled.dump");
    write(f, header(2) + "ITEM: ATOMS id type xs ys zs diameter\n1 1 0.1 0.2 0.3 1\n"
                         "2 1 0.5 0.5 0.5 1\n");
    const Packing p = read_lammps_dump(f.string()).packing;
    ASSERT_EQ(p.size(), 2u);
    EXPECT_NEAR((p.r[0] - Vec3(1.0, 2.0, 3.0)).norm(), 0.0, 1e-12); // measured from lo
    EXPECT_DOUBLE_EQ(p.R[0], 0.5);
}

TEST(LammpsDump, ErrorsNameFileLineAndReason) {
    const fs::path a = scratch("fixed.dump");
    write(a, header(1, "pp ff pp") + "ITEM: ATOMS id type x y z radius\n1 1 0 0 0 0.5\n");
    EXPECT_EQ(error_of(a), a.string() + ":5: boundary 'ff' is not periodic (need 'pp pp pp')");
    const fs::path b = scratch("noradius.dump");
    write(b, header(1) + "ITEM: ATOMS id type x y z\n1 1 0 0 0\n");
    EXPECT_EQ(error_of(b), b.string() + ":9: no 'radius' or 'diameter' column");
    const fs::path c = scratch("short.dump");
    write(c, header(2) + "ITEM: ATOMS id type x y z radius\n1 1 0 0 0 0.5\n2 1 0 0\n");
    EXPECT_EQ(error_of(c), c.string() + ":11: atom line has 4 columns, expected 6");
    const fs::path d = scratch("truncated.dump");
    write(d, header(3) + "ITEM: ATOMS id type x y z radius\n1 1 0 0 0 0.5\n");
    EXPECT_EQ(error_of(d), d.string() + ":10: unexpected end of file, expected an atom line");
    const fs::path e = scratch("badnumber.dump");
    write(e, header(1) + "ITEM: ATOMS id type x y z radius\n1 1 0 zero 0 0.5\n");
    EXPECT_EQ(error_of(e), e.string() + ":10: position 'zero' is not a number");
    const fs::path g = scratch("badid.dump");
    write(g, header(1) + "ITEM: ATOMS id type x y z radius\n1.5 1 0 0 0 0.5\n");
    EXPECT_EQ(error_of(g), g.string() + ":10: atom id '1.5' is not an integer");
    const fs::path h = scratch("badbox.dump");
    write(h, "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 1\n"
             "0 x\n");
    EXPECT_EQ(error_of(h), h.string() + ":7: box bound 'x' is not a number");
    EXPECT_EQ(error_of(scratch("missing.dump")),
              scratch("missing.dump").string() + ": no such file");
}

TEST(LammpsDump, SamePositionsAsTheLammpsBinaryWrote) {
    if (!fs::exists("/usr/bin/lmp")) GTEST_SKIP() << "/usr/bin/lmp not installed";
    // LAMMPS places 108 spheres of diameter 0.8 on a perturbed fcc lattice, writes a dump and
    // a data file; the dump read here must give the data file's positions / 0.8.
    const fs::path dir = scratch("lmp");
    fs::create_directories(dir);
    write(dir / "in.lmp", "units lj\natom_style sphere\nboundary p p p\nlattice fcc 0.5\n"
                          "region box block 0 3 0 3 0 3\ncreate_box 1 box\n"
                          "create_atoms 1 box\nset type 1 diameter 0.8\n"
                          "displace_atoms all random 0.05 0.05 0.05 4711 units box\n"
                          "write_dump all custom dump.txt id type x y z radius modify format "
                          "float %.17g\nwrite_data data.lmp\n");
    const std::string cmd = "cd '" + dir.string() + "' && /usr/bin/lmp -in in.lmp -log none " +
                            "-screen none > lmp.out 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << "lammps failed, see " << dir / "lmp.out";
    const LammpsDump imp = read_lammps_dump_snapshot((dir / "dump.txt").string());
    const Packing& p = imp.imported.packing;
    ASSERT_EQ(p.size(), 108u);
    EXPECT_NEAR(imp.length_unit, 0.8, 1e-14);
    // Data file, atom style sphere: id type diameter density x y z [ix iy iz].
    std::ifstream in(dir / "data.lmp");
    std::string line;
    while (std::getline(in, line) && line.rfind("Atoms", 0) != 0) {
    }
    std::getline(in, line); // blank
    int matched = 0;
    while (std::getline(in, line) && !line.empty()) {
        std::istringstream s(line);
        long id;
        int type;
        double dia, rho;
        Vec3 x;
        s >> id >> type >> dia >> rho >> x[0] >> x[1] >> x[2];
        const auto it = std::find(imp.ids.begin(), imp.ids.end(), id);
        ASSERT_NE(it, imp.ids.end());
        const std::size_t k = it - imp.ids.begin();
        const Vec3 d = p.cell.branch(p.r[k], x / 0.8);
        EXPECT_LT(d.norm(), 1e-12) << "atom " << id;
        EXPECT_NEAR(p.R[k], 0.5, 1e-14);
        ++matched;
    }
    EXPECT_EQ(matched, 108);
}
