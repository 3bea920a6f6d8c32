// io/ formats: round trips through LAMMPS data and dump, extended XYZ and HDF5 keep the
// positions, radii and cell; the Debian LAMMPS binary reads our data file; malformed files
// are named with their line; the .vtu has the right counts; the picture shows what it should.
#include "analysis/backbone.hpp"
#include "geometry/lattice.hpp"
#include "io/formats.hpp"
#include "io/formats_picture.hpp"
#include "io/shipped_files.hpp"
#include "io/text_file.hpp"
#include "protocol/recipe.hpp"

#include "fixtures.hpp"
#include "fixtures_prepared.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include <unistd.h>

using namespace granpack;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() {
    static const fs::path d = test::scratch_dir("formats");
    return d;
}

std::string tmp(const std::string& name) {
    return (temp_dir() / name).string();
}

/// An equilibrated frictionless packing of 108 spheres (state A, about 3 s), made once.
const Packing& equilibrated() {
    static const Packing p = test::prepare_state("A", 108, 3).p;
    return p;
}

/// Polydisperse spheres at random places, non-trivial velocities, a non-cubic cell.
Packing polydisperse(int n) {
    Packing p;
    p.cell.L = Vec3(7.25, 6.5, 8.125);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    // Random placement, but no pair may interpenetrate by more than 0.4 of the smaller
    // radius: the readers refuse beyond half of it (io::check_geometry_on_entry), and the
    // overlaps left are the contacts the text readers rebuild.
    for (int i = 0; i < n; ++i) {
        Vec3 r;
        double R = 0.0;
        for (bool ok = false; !ok;) {
            r = Vec3(u(rng) * p.cell.L.x(), u(rng) * p.cell.L.y(), u(rng) * p.cell.L.z());
            R = 0.2 + 0.25 * u(rng);
            ok = true;
            for (int j = 0; j < i && ok; ++j)
                ok = p.R[j] + R - p.cell.branch(p.r[j], r).norm() < 0.4 * std::min(R, p.R[j]);
        }
        p.r.push_back(r);
        p.R.push_back(R);
        p.v.emplace_back(u(rng) - 0.5, u(rng) - 0.5, 1e-7 * (u(rng) - 0.5));
        p.omega.emplace_back(u(rng), -u(rng), 1e-12 * u(rng));
    }
    p.material.kappa = 181000.0;
    p.material.mu = 0.3;
    return p;
}

void expect_same_spheres(const Packing& a, const Packing& b, double tol, bool velocities) {
    ASSERT_EQ(a.size(), b.size());
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(a.cell.L[k], b.cell.L[k], tol * a.cell.L[k]) << "cell " << k;
    for (std::size_t i = 0; i < a.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
            // a coordinate next to 0 may come back next to L: compare across the boundary
            double d = std::abs(a.r[i][k] - b.r[i][k]);
            d = std::min(d, a.cell.L[k] - d);
            ASSERT_LE(d, tol * a.cell.L[k]) << "sphere " << i << " axis " << k;
        }
        ASSERT_NEAR(a.R[i], b.R[i], tol * a.R[i]) << "sphere " << i;
        if (velocities) {
            ASSERT_EQ((a.v[i] - b.v[i]).norm(), 0.0) << "velocity of sphere " << i;
            ASSERT_EQ((a.omega[i] - b.omega[i]).norm(), 0.0) << "angular velocity of sphere " << i;
        }
    }
}

/// Force-carrying contacts of `b` (rebuilt from overlaps) are those of `a` with the same N.
void expect_same_contacts(const Packing& a, const Packing& b) {
    std::map<std::pair<int, int>, double> N;
    for (const auto& c : a.contacts)
        if (c.N > 0.0) N[{c.i, c.j}] = c.N;
    std::size_t seen = 0;
    for (const auto& c : b.contacts) {
        if (c.N <= 0.0) continue;
        const auto it = N.find({c.i, c.j});
        ASSERT_NE(it, N.end()) << "contact " << c.i << "-" << c.j << " is new";
        EXPECT_NEAR(c.N, it->second, 1e-9 * it->second);
        EXPECT_EQ(c.T.norm(), 0.0); // not stored in text formats
        ++seen;
    }
    EXPECT_EQ(seen, N.size());
    EXPECT_GT(seen, a.size()); // a real network: z > 2
}

/// The FileError message of reading `text` as format f.
std::string error_of(const std::string& name, const std::string& text, io::Format f) {
    const std::string path = tmp(name);
    test::write_file(path, text);
    try {
        io::read_any(path, f);
    } catch (const io::FileError& e) {
        return e.what();
    }
    return "no error";
}

std::string run(const std::string& cmd) {
    std::string out;
    FILE* f = popen(cmd.c_str(), "r");
    if (!f) return out;
    std::array<char, 4096> buf;
    while (fgets(buf.data(), buf.size(), f))
        out += buf.data();
    pclose(f);
    return out;
}

} // namespace

TEST(Formats, NamesAndExtensions) {
    EXPECT_EQ(*io::format_from_extension("a/b.H5"), io::Format::h5);
    EXPECT_EQ(*io::format_from_extension("x.lmp"), io::Format::lammps_data);
    EXPECT_EQ(*io::format_from_extension("x.data"), io::Format::lammps_data);
    EXPECT_EQ(*io::format_from_extension("x.lammpstrj"), io::Format::lammps_dump);
    EXPECT_EQ(*io::format_from_extension("x.extxyz"), io::Format::xyz);
    EXPECT_EQ(*io::format_from_extension("x.vtu"), io::Format::vtu);
    EXPECT_FALSE(io::format_from_extension("x.pdb"));
    EXPECT_EQ(io::format_from_name("dump"), io::Format::lammps_dump);
    EXPECT_THROW(io::format_from_name("pdb"), io::FileError);
    EXPECT_FALSE(io::readable(io::Format::vtu));
    EXPECT_THROW(io::read_any(tmp("x.vtu"), io::Format::vtu), io::FileError);
}

// Text formats write the shortest decimal that reads back to the same double: round trips are
// exact for positions, radii, velocities and the cell.
TEST(Formats, TextRoundTripsAreExact) {
    const Packing& p = equilibrated();
    for (io::Format f : {io::Format::lammps_data, io::Format::xyz, io::Format::h5}) {
        SCOPED_TRACE(io::format_name(f));
        const std::string path = tmp("rt." + io::format_name(f));
        io::write_any(path, p, f);
        const io::Imported back = io::read_any(path, f);
        expect_same_spheres(p, back.packing, 0.0, true);
        EXPECT_EQ(back.packing.material.kappa, p.material.kappa);
        EXPECT_EQ(back.packing.material.mu, p.material.mu);
        EXPECT_EQ(back.packing.material.nu, p.material.nu);
        EXPECT_EQ(back.packing.steps, p.steps);
        if (f == io::Format::h5) {
            EXPECT_TRUE(back.tangential_forces_known);
            EXPECT_EQ(back.packing.contacts.size(), p.contacts.size());
        } else {
            EXPECT_FALSE(back.tangential_forces_known);
            expect_same_contacts(p, back.packing);
        }
    }
}

TEST(Formats, ExportsListSpheresByIdAndLammpsKeepsTheIds) {
    // A packing as a checkpoint in the middle of equilibrate holds it: renumbered, with ids.
    ASSERT_TRUE(equilibrated().id.empty()) << "equilibrate should leave the spheres in id order";
    Packing p = equilibrated();
    renumber(p, spatial_order(p));
    ASSERT_FALSE(std::is_sorted(p.id.begin(), p.id.end())) << "expected a renumbered packing";
    // HDF5: the engine's order with the ids.
    const std::string h5 = tmp("ids.h5");
    io::write_any(h5, p, io::Format::h5);
    EXPECT_EQ(io::read_any(h5).packing.id, p.id);
    // xyz (no id column): sphere of id k on row k.
    const std::string xyz = tmp("ids.xyz");
    io::write_any(xyz, p, io::Format::xyz);
    const Packing x = io::read_any(xyz).packing;
    ASSERT_EQ(x.size(), p.size());
    EXPECT_TRUE(x.id.empty());
    for (std::size_t k = 0; k < p.size(); ++k)
        EXPECT_EQ(x.r[p.id[k] - 1], p.r[k]) << "id " << p.id[k];
    // LAMMPS ids that are not 1..n (a user's file) come in as ids and go out unchanged.
    Packing q = io::in_id_order(p);
    EXPECT_TRUE(q.id.empty()) << "back in id order, ids 1..n are dropped";
    q.id.resize(q.size());
    for (std::size_t k = 0; k < q.size(); ++k)
        q.id[k] = 1000 + 3 * static_cast<std::int64_t>(k);
    for (io::Format f : {io::Format::lammps_data, io::Format::lammps_dump}) {
        SCOPED_TRACE(io::format_name(f));
        const std::string path = tmp("ids." + io::format_name(f));
        io::write_any(path, q, f);
        const Packing back = io::read_any(path, f).packing;
        EXPECT_EQ(back.id, q.id);
        const std::string again = tmp("ids_again." + io::format_name(f));
        io::write_any(again, back, f);
        EXPECT_EQ(io::read_any(again, f).packing.id, q.id);
        std::ifstream a(path);
        std::string line;
        int rows = 0;
        while (std::getline(a, line))
            rows += line.rfind("1000 ", 0) == 0;
        EXPECT_GT(rows, 0) << "no atom line starts with the first id";
    }
    // A dump numbered from 0 (no positive ids to keep) reads in its id order, ids dropped.
    const std::string zero = tmp("ids_from_zero.dump");
    std::ofstream(zero)
        << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n"
           "0 4\n0 4\n0 4\nITEM: ATOMS id type x y z radius\n"
           "1 1 3 1 1 0.5\n0 1 1 1 1 0.5\n";
    const Packing z = io::read_any(zero).packing;
    EXPECT_TRUE(z.id.empty());
    ASSERT_EQ(z.size(), 2u);
    EXPECT_LT(z.r[0].x(), z.r[1].x()) << "id 0 first";
}

TEST(Formats, DumpRoundTripIsExactToAFewUlps) {
    const Packing& p = equilibrated();
    const std::string path = tmp("rt.dump");
    io::write_lammps_dump(path, p);
    io::ImportOptions material; // a dump does not hold the material: say it
    material.kappa = p.material.kappa;
    material.nu = p.material.nu;
    const io::Imported back = io::read_any(path, io::Format::lammps_dump, material);
    // The reader divides by the mean diameter (1 here) and wraps: a few ulps at most.
    expect_same_spheres(p, back.packing, 1e-14, false);
    EXPECT_EQ(back.packing.steps, p.steps);
    expect_same_contacts(p, back.packing);
}

TEST(Formats, PolydisperseRoundTripsKeepRadiiAndCell) {
    const Packing p = polydisperse(300);
    for (io::Format f : {io::Format::lammps_data, io::Format::xyz}) {
        SCOPED_TRACE(io::format_name(f));
        const std::string path = tmp("poly." + io::format_name(f));
        io::write_any(path, p, f);
        const io::Imported back = io::read_any(path, f);
        expect_same_spheres(p, back.packing, 0.0, true);
        EXPECT_EQ(back.packing.material.mu, 0.3);
        EXPECT_EQ(back.packing.material.kappa, 181000.0);
        // contacts rebuilt from overlaps, Hertz with the file's kappa
        std::size_t overlaps = 0;
        for (std::size_t i = 0; i < p.size(); ++i)
            for (std::size_t j = i + 1; j < p.size(); ++j)
                if (p.cell.branch(p.r[i], p.r[j]).norm() < p.R[i] + p.R[j]) ++overlaps;
        EXPECT_EQ(back.packing.contacts.size(), overlaps);
    }
}

TEST(Formats, ImportOptionsOverrideTheFile) {
    const Packing p = polydisperse(50);
    const std::string path = tmp("override.xyz");
    io::write_xyz(path, p);
    io::ImportOptions o;
    o.mu = std::numeric_limits<double>::infinity();
    o.kappa = 5000.0;
    const io::Imported back = io::read_any(path, o);
    EXPECT_TRUE(std::isinf(back.packing.material.mu));
    EXPECT_EQ(back.packing.material.kappa, 5000.0);
}

// Foreign files: OVITO-style extended XYZ with extra columns and LAMMPS data with image flags.
TEST(Formats, ReadsForeignVariants) {
    test::write_file(tmp("ovito.xyz"),
                     "3\nLattice=\"4.0 0.0 0.0 0.0 5.0 0.0 0.0 0.0 6.0\" "
                     "Properties=species:S:1:id:I:1:pos:R:3:radii:R:1 Time=0.5 pbc=\"T T T\"\n"
                     "Si 1 0.5 0.5 0.5 0.5\nSi 2 1.5 0.5 0.5 0.5\nSi 3 -0.5 5.5 3 0.45\n");
    const io::Imported x = io::read_any(tmp("ovito.xyz"));
    ASSERT_EQ(x.packing.size(), 3u);
    EXPECT_EQ(x.packing.cell.L, Vec3(4, 5, 6));
    EXPECT_EQ(x.packing.r[2], Vec3(3.5, 0.5, 3.0)); // wrapped into the cell
    EXPECT_EQ(x.packing.R[2], 0.45);
    EXPECT_EQ(x.packing.v[0], Vec3::Zero());

    test::write_file(tmp("imageflags.data"),
                     "LAMMPS data file via write_data\n\n2 atoms\n1 atom types\n\n"
                     "-2.0 2.0 xlo xhi\n-2.5 2.5 ylo yhi\n0 5 zlo zhi\n\nAtoms # sphere\n\n"
                     "7 1 1.0 1.9098593171027443 0.0 0.0 1.0 0 0 0\n"
                     "3 1 1.2 1.9098593171027443 0.9 0.0 1.0 0 1 0\n\nVelocities\n\n"
                     "3 0.1 0.2 0.3 0 0 1\n7 0 0 0 0 0 0\n");
    const io::Imported d = io::read_any(tmp("imageflags.data"));
    ASSERT_EQ(d.packing.size(), 2u);
    EXPECT_EQ(d.packing.cell.L, Vec3(4, 5, 5));
    // ordered by id: id 3 first; positions relative to the box origin
    EXPECT_EQ(d.packing.R[0], 0.6);
    EXPECT_NEAR((d.packing.r[0] - Vec3(2.9, 2.5, 1.0)).norm(), 0.0, 1e-15);
    EXPECT_EQ(d.packing.v[0], Vec3(0.1, 0.2, 0.3));
    EXPECT_EQ(d.packing.omega[0], Vec3(0, 0, 1));
    // centres 0.9 apart, radii 0.6 + 0.5: one contact, h = 0.2
    ASSERT_EQ(d.packing.contacts.size(), 1u);
    EXPECT_NEAR(d.packing.contacts[0].h, 0.2, 1e-12);
}

TEST(Formats, MalformedFilesNameTheLine) {
    using io::Format;
    const std::string data_head = "title\n\n2 atoms\n1 atom types\n0 4 xlo xhi\n0 4 ylo yhi\n"
                                  "0 4 zlo zhi\n\nAtoms # sphere\n\n";
    EXPECT_NE(error_of("bad1.data", data_head + "1 1 1.0 1.9 0.5 0.5 0.5\n2 1 1.0 1.9 1.5 x 0.5\n",
                       Format::lammps_data)
                  .find("bad1.data:12: y 'x' is not a number"),
              std::string::npos);
    EXPECT_NE(error_of("bad2.data", data_head + "1 1 1.0 1.9 0.5 0.5\n", Format::lammps_data)
                  .find("bad2.data:11: atom line has 6 columns"),
              std::string::npos);
    EXPECT_NE(error_of("bad3.data", data_head + "1 1 1.0 1.9 0.5 0.5 0.5\n", Format::lammps_data)
                  .find("bad3.data:11: unexpected end of file"),
              std::string::npos);
    EXPECT_NE(error_of("bad4.data", "title\n\n2 atoms\n0 1 0 xy xz yz\n", Format::lammps_data)
                  .find("bad4.data:4: triclinic"),
              std::string::npos);
    EXPECT_NE(error_of("bad5.data",
                       "title\n\n2 atoms\n1 atom types\n0 4 xlo xhi\n0 4 ylo yhi\n"
                       "0 4 zlo zhi\n\nAtoms # atomic\n\n",
                       Format::lammps_data)
                  .find("bad5.data:9: atom style 'atomic'"),
              std::string::npos);
    EXPECT_NE(error_of("bad6.data",
                       data_head + "1 1 1.0 1.9 0.5 0.5 0.5\n2 1 1.0 1.9 1.5 0.5 0.5\n"
                                   "\nBonds\n\n1 1 1 2\n",
                       Format::lammps_data)
                  .find("bad6.data:14: section 'Bonds' is not read"),
              std::string::npos);
    EXPECT_NE(error_of("bad7.data", "title\n\n2 atomz\n", Format::lammps_data)
                  .find("bad7.data:3: unknown header line"),
              std::string::npos);
    EXPECT_NE(
        error_of("bad1.xyz",
                 "2\nLattice=\"4 0 0 0 4 0 0 0 4\" Properties=species:S:1:pos:R:3:radius:R:1\n"
                 "G 1 1 1 0.5\nG 2 2 0.5\n",
                 Format::xyz)
            .find("bad1.xyz:4: atom line has 4 columns, Properties give 5"),
        std::string::npos);
    EXPECT_NE(error_of("bad2.xyz", "2\nProperties=species:S:1:pos:R:3:radius:R:1\n", Format::xyz)
                  .find("bad2.xyz:2: no Lattice"),
              std::string::npos);
    EXPECT_NE(error_of("bad3.xyz",
                       "1\nLattice=\"4 0 0 0 4 0 0 0 4\" Properties=species:S:1:pos:R:3\nG 1 1 1\n",
                       Format::xyz)
                  .find("bad3.xyz:2: Properties lack radius"),
              std::string::npos);
    EXPECT_NE(
        error_of("bad4.xyz",
                 "1\nLattice=\"4 0 0 1 4 0 0 0 4\" Properties=species:S:1:pos:R:3:radius:R:1\n",
                 Format::xyz)
            .find("bad4.xyz:2: non-orthogonal"),
        std::string::npos);
    EXPECT_NE(
        error_of("bad.dump",
                 "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 4\n0 "
                 "4\n0 4\nITEM: ATOMS id type x y z radius\n1 1 0.5 0.5\n",
                 Format::lammps_dump)
            .find("bad.dump:10: atom line has 4 columns"),
        std::string::npos);
    EXPECT_NE(error_of("missing.h5", "", Format::h5).find("missing.h5"), std::string::npos);
    try {
        io::read_any(tmp("nonexistent.data"));
        FAIL() << "no error";
    } catch (const io::FileError& e) {
        EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos);
    }
}

// The one text reader of the data, dump and xyz readers: lines counted with CRLF ends and
// blank lines, numbers read exactly (shortest decimal forms round-trip), every error naming
// file, line and field.
TEST(TextReader, CountsLinesParsesExactlyAndNamesFileLineAndField) {
    const std::string path = tmp("reader.txt");
    std::ofstream(path, std::ios::binary) << "first line\r\n\n0.1 +2.5e-3 7 inf\r\n-12 1.5x\n";
    io::TextReader rd(path);
    std::string line;
    ASSERT_TRUE(rd.next(line));
    EXPECT_EQ(line, "first line"); // '\r' dropped
    ASSERT_TRUE(rd.next(line));
    EXPECT_TRUE(io::blank(line));
    const auto t = io::split(rd.need("numbers"));
    ASSERT_EQ(t.size(), 4u);
    EXPECT_EQ(rd.line_number(), 3);
    EXPECT_EQ(rd.number(t[0], "x"), 0.1);
    EXPECT_EQ(rd.number(t[1], "x"), 2.5e-3);
    EXPECT_EQ(rd.integer(t[2], "count"), 7);
    auto error = [&](auto&& f) -> std::string {
        try {
            f();
        } catch (const io::FileError& e) {
            return e.what();
        }
        return "no error";
    };
    EXPECT_EQ(error([&] { rd.number(t[3], "radius"); }), path + ":3: radius 'inf' is not finite");
    EXPECT_EQ(error([&] { rd.integer(t[0], "atom id"); }),
              path + ":3: atom id '0.1' is not an integer");
    const auto u = io::split(rd.need("more"));
    EXPECT_EQ(rd.integer(u[0], "id"), -12);
    EXPECT_EQ(error([&] { rd.number(u[1], "vx"); }), path + ":4: vx '1.5x' is not a number");
    EXPECT_EQ(error([&] { rd.need("an atom line"); }),
              path + ":4: unexpected end of file, expected an atom line");
    EXPECT_EQ(error([&] { io::TextReader missing(tmp("missing.txt")); }),
              tmp("missing.txt") + ": no such file");
    // What fmt writes as the shortest form reads back to the same bits.
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u01(-1e3, 1e3);
    for (int k = 0; k < 1000; ++k) {
        const double x = u01(rng);
        EXPECT_EQ(*io::to_double(fmt::format("{}", x)), x);
    }
    EXPECT_EQ(io::strip_comment("Atoms # sphere"), "Atoms ");
}

// One lookup for the scripts and data granpack ships (plot.py for `plot`, paper_report.py and
// paper_targets.json for `paper`): the variable named first, then the installed copy, then the
// source tree of this build; a miss names every place looked at and the variable.
TEST(ShippedFiles, EnvironmentThenInstallThenSourceTree) {
    const fs::path source = fs::path(GRANPACK_SOURCE_DIR);
    for (const char* f : {"scripts/plot.py", "scripts/paper_report.py", "data/paper_targets.json"})
        EXPECT_TRUE(fs::equivalent(io::shipped_file(f), source / f)) << f;
    const std::string mine = tmp("my_plot.py");
    std::ofstream(mine) << "# stand-in\n";
    ::setenv("GRANPACK_TEST_SCRIPT", mine.c_str(), 1);
    EXPECT_EQ(io::shipped_file("scripts/plot.py", "GRANPACK_TEST_SCRIPT"), fs::path(mine));
    ::setenv("GRANPACK_TEST_SCRIPT", tmp("absent.py").c_str(), 1);
    EXPECT_TRUE(fs::equivalent(io::shipped_file("scripts/plot.py", "GRANPACK_TEST_SCRIPT"),
                               source / "scripts/plot.py"));
    try {
        io::shipped_file("scripts/no_such_script.py", "GRANPACK_TEST_SCRIPT");
        FAIL() << "no error";
    } catch (const io::FileError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(tmp("absent.py")), std::string::npos) << what;
        EXPECT_NE(what.find((source / "scripts/no_such_script.py").string()), std::string::npos)
            << what;
        EXPECT_NE(what.find("set GRANPACK_TEST_SCRIPT"), std::string::npos) << what;
    }
    ::unsetenv("GRANPACK_TEST_SCRIPT");
    EXPECT_EQ(io::python_interpreter("/opt/py"), "/opt/py");
    EXPECT_EQ(io::run_program({"sh", "-c", "exit 3"}), 3);
}

// Debian's /usr/bin/lmp reads our data file: same atoms and the same box. It then writes its
// own data file and a dump, which granpack reads back to the same positions.
TEST(Formats, LammpsReadsOurDataFile) {
    if (!fs::exists("/usr/bin/lmp"))
        GTEST_SKIP() << "/usr/bin/lmp not installed (Debian package lammps)";
    const Packing& p = equilibrated();
    const std::string data = tmp("for_lammps.data");
    io::write_lammps_data(data, p);
    const std::string in = tmp("read.in");
    test::write_file(
        in, "units lj\natom_style sphere\nboundary p p p\nread_data " + data +
                "\nprint \"GRANPACK natoms $(atoms) lx $(lx:%.17g) ly $(ly:%.17g) lz $(lz:%.17g) "
                "mass $(mass(all):%.17g)\"\n"
                "write_data " +
                tmp("from_lammps.data") + "\nwrite_dump all custom " + tmp("from_lammps.dump") +
                " id type x y z radius vx vy vz modify format float %.17g\n");
    const std::string out =
        run("cd " + temp_dir().string() + " && /usr/bin/lmp -in " + in + " -log none -nocite 2>&1");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(
        out, m, std::regex("GRANPACK natoms (\\d+) lx (\\S+) ly (\\S+) lz (\\S+) mass (\\S+)")))
        << out;
    EXPECT_EQ(std::stoul(m[1]), p.size());
    EXPECT_EQ(std::stod(m[2]), p.cell.L.x());
    EXPECT_EQ(std::stod(m[3]), p.cell.L.y());
    EXPECT_EQ(std::stod(m[4]), p.cell.L.z());
    // density 6/pi: LAMMPS' per-atom mass rho pi d^3 / 6 is granpack's 8 R^3
    double mass = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        mass += p.mass(i);
    EXPECT_NEAR(std::stod(m[5]), mass, 1e-12 * mass);

    const io::Imported d = io::read_any(tmp("from_lammps.data"));
    expect_same_spheres(p, d.packing, 1e-15, false);
    for (std::size_t i = 0; i < p.size(); ++i)
        ASSERT_NEAR((d.packing.v[i] - p.v[i]).norm(), 0.0, 1e-15 * (1.0 + p.v[i].norm()));
    const io::Imported u = io::read_any(tmp("from_lammps.dump"));
    expect_same_spheres(p, u.packing, 1e-14, false);
}

TEST(Formats, VtuHasSpheresAndContactLines) {
    const Packing& p = equilibrated();
    const std::string path = tmp("net.vtu");
    const io::SphereFields f = io::sphere_fields(p);
    io::write_vtu(path, p, f);
    const std::string x = test::file_text(path);
    std::size_t crossing = 0;
    for (const auto& c : p.contacts)
        if ((p.r[c.j] - p.r[c.i] - p.cell.branch(p.r[c.i], p.r[c.j])).norm() > 1e-9) ++crossing;
    EXPECT_GT(crossing, 0u); // a periodic packing has contacts across the boundary
    const std::string piece = "<Piece NumberOfPoints=\"" + std::to_string(p.size() + crossing) +
                              "\" NumberOfCells=\"" + std::to_string(p.size() + p.contacts.size()) +
                              "\">";
    EXPECT_NE(x.find(piece), std::string::npos) << piece;
    for (const char* name : {"radius", "velocity", "coordination", "rattler", "Q6", "normal_force",
                             "tangential_force", "connectivity", "offsets", "types"})
        EXPECT_NE(x.find(std::string("Name=\"") + name + "\""), std::string::npos) << name;
    // The fields are analysis' own: a frictionless packing's backbone is isostatic-ish, Q6 in (0,1)
    const analysis::Backbone bb = analysis::find_backbone(p);
    EXPECT_EQ(f.coordination, bb.backbone_contacts);
    for (double q : f.Q6) {
        EXPECT_GT(q, 0.0);
        EXPECT_LT(q, 1.0);
    }
}

TEST(Formats, RenderShowsColouredSpheresAndRattlers) {
    // One sphere in the middle of a big cell seen along z: a disc of area pi (R scale)^2.
    Packing one;
    one.cell.L = Vec3(10, 10, 10);
    one.r = {Vec3(5, 5, 5)};
    one.R = {2.0};
    io::RenderOptions o;
    o.size = 400;
    o.azimuth_deg = 0;
    o.elevation_deg = 90;
    o.cell_edges = false;
    o.legend = false;
    o.supersample = 1;
    const io::Image img = io::render_packing(one, {6}, {0}, o);
    ASSERT_EQ(img.width, 400);
    ASSERT_EQ(img.height, 400);
    int covered = 0;
    double cx = 0.0, cy = 0.0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const auto* c = img.at(x, y);
            if (!(c[0] == 255 && c[1] == 255 && c[2] == 255)) {
                ++covered;
                cx += x;
                cy += y;
            }
        }
    // frame = cell grown by R on each side, 14 a wide, over 0.94 of the pixels
    const double scale = 0.94 * 400 / 14.0;
    EXPECT_NEAR(covered, M_PI * std::pow(2.0 * scale, 2), 0.02 * M_PI * std::pow(2.0 * scale, 2));
    // the sphere at the cell's centre is drawn at the picture's centre
    ASSERT_GT(covered, 0);
    EXPECT_NEAR(cx / covered, 199.5, 0.5);
    EXPECT_NEAR(cy / covered, 199.5, 0.5);

    // 4000 spheres coloured by z = 4..8, then one rattler in front: grey pixels appear where
    // it is drawn, and nowhere else does the picture change.
    Packing big = fcc_lattice(10, 0.6, 0.0, 1);
    std::vector<int> z(big.size(), 6);
    std::vector<char> rattler(big.size(), 0);
    for (std::size_t i = 0; i < big.size(); ++i)
        z[i] = 4 + static_cast<int>(i % 5);
    io::RenderOptions dflt;
    const io::Image none = io::render_packing(big, z, rattler, dflt);
    // the sphere nearest the viewer is visible: make it a rattler
    const Vec3 e(std::cos(25 * M_PI / 180) * std::cos(35 * M_PI / 180),
                 std::cos(25 * M_PI / 180) * std::sin(35 * M_PI / 180), std::sin(25 * M_PI / 180));
    std::size_t front = 0;
    for (std::size_t i = 0; i < big.size(); ++i)
        if (big.r[i].dot(e) > big.r[front].dot(e)) front = i;
    rattler[front] = 1;
    const io::Image with = io::render_packing(big, z, rattler, dflt);
    auto greys = [](const io::Image& im, int rows) {
        int g = 0;
        for (int y = 0; y < rows; ++y)
            for (int x = 0; x < im.width; ++x) {
                const auto* c = im.at(x, y);
                if (c[0] == c[1] && c[1] == c[2] && c[0] > 60 && c[0] < 250) ++g;
            }
        return g;
    };
    const int view_rows = with.width; // the legend strip lies below
    EXPECT_GT(greys(with, view_rows), greys(none, view_rows) + 100);
    // Without rattlers the spheres fill the middle of the view in colour (channels unequal).
    int coloured = 0, changed = 0;
    for (int y = 0; y < view_rows; ++y)
        for (int x = 0; x < none.width; ++x) {
            const auto* c = none.at(x, y);
            coloured += !(c[0] == c[1] && c[1] == c[2]);
            const auto* w = with.at(x, y);
            changed += !(c[0] == w[0] && c[1] == w[1] && c[2] == w[2]);
        }
    const int view = none.width * view_rows;
    EXPECT_GT(coloured, view / 3);
    // Only the front sphere's disc changes: its radius 0.5 a is a small fraction of the view.
    EXPECT_GT(changed, 100);
    EXPECT_LT(changed, view / 100) << "the rattler changed more than its own disc";

    const std::string png = tmp("picture.png");
    io::write_png(png, with);
    const io::Image back = io::read_png(png);
    EXPECT_EQ(back.width, with.width);
    EXPECT_EQ(back.height, with.height);
    EXPECT_EQ(back.rgb, with.rgb);
}
