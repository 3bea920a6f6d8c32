// io/ owns files: the HDF5 packing file (docs/FORMAT.md) and the exchange formats of
// docs/IMPORT_EXPORT.md. It reads and writes Packings and never decides physics. It may call
// geometry/, contact/ for contacts rebuilt from overlaps, and analysis/ for the per-sphere fields
// of .vtu and pictures.
#include "io/formats.hpp"

#include "analysis/backbone.hpp"
#include "analysis/bond_order.hpp"
#include "contact/overlaps.hpp"
#include "granpack/version.hpp"
#include "io/text_file.hpp"
#include "io/validate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>

namespace granpack::io {

namespace {

/// x - lo wrapped into [0, L); values already inside are kept bit for bit (a round trip
/// through a file must not move a sphere by an ulp).
double wrap_coordinate(double x, double lo, double L) {
    double s = x - lo;
    if (s >= 0.0 && s < L) return s;
    s -= std::floor(s / L) * L;
    return s >= L ? 0.0 : s;
}

/// The material as "kappa=... mu=... nu=... zeta=... pressure_kPa=..." (shortest round-trip
/// decimal forms, "inf" for an infinite mu).
std::string material_pairs(const Packing& p) {
    return fmt::format("kappa={} mu={} nu={} zeta={} pressure_kPa={} time={} steps={} seed={}",
                       p.material.kappa, p.material.mu, p.material.nu, p.material.zeta,
                       p.pressure_kPa, p.time, p.steps, p.seed);
}

/// Apply key=value pairs written by material_pairs, then the overrides of `opt`.
void apply_material(Packing& p, const std::map<std::string, std::string>& kv,
                    const ImportOptions& opt, const TextReader& rd) {
    auto get = [&](const char* key, double& target) {
        const auto it = kv.find(key);
        if (it == kv.end()) return;
        const auto x = to_double(it->second);
        if (!x)
            rd.fail(std::string("header value ") + key + "='" + it->second + "' is not a number");
        target = *x;
    };
    get("kappa", p.material.kappa);
    get("mu", p.material.mu);
    get("nu", p.material.nu);
    get("zeta", p.material.zeta);
    get("pressure_kPa", p.pressure_kPa);
    get("time", p.time);
    // Counts written as numbers: a value outside [0, 2^64) cast to an integer is undefined.
    auto get_count = [&](const char* key, std::uint64_t& target) {
        if (!kv.count(key)) return;
        double x = 0.0;
        get(key, x);
        if (!(x >= 0.0 && x < 18446744073709551616.0))
            rd.fail(std::string("header value ") + key + "='" + kv.at(key) +
                    "' is not a count in [0, 2^64)");
        target = static_cast<std::uint64_t>(x);
    };
    get_count("steps", p.steps);
    get_count("seed", p.seed);
    if (opt.kappa) p.material.kappa = *opt.kappa;
    if (opt.mu) p.material.mu = *opt.mu;
    if (opt.nu) p.material.nu = *opt.nu;
    if (opt.zeta) p.material.zeta = *opt.zeta;
    if (opt.pressure_kPa) p.pressure_kPa = *opt.pressure_kPa;
    if (!(p.material.kappa > 0.0)) rd.fail("kappa must be positive");
    if (!(p.material.mu >= 0.0)) rd.fail("mu must be >= 0");
}

/// key=value pairs of a line; values may be double-quoted ("T T T").
std::map<std::string, std::string> key_values(const std::string& s, const TextReader& rd) {
    std::map<std::string, std::string> kv;
    std::size_t k = 0;
    while (k < s.size()) {
        while (k < s.size() && std::isspace(static_cast<unsigned char>(s[k])))
            ++k;
        if (k >= s.size()) break;
        const std::size_t key0 = k;
        while (k < s.size() && s[k] != '=' && !std::isspace(static_cast<unsigned char>(s[k])))
            ++k;
        const std::string key = s.substr(key0, k - key0);
        if (k >= s.size() || s[k] != '=') {
            kv.insert_or_assign(key,
                                std::string(1, 'T')); // a bare key is a true flag in extended XYZ
            continue;
        }
        ++k;
        std::string value;
        if (k < s.size() && s[k] == '"') {
            const std::size_t close = s.find('"', k + 1);
            if (close == std::string::npos)
                rd.fail("unterminated quote in the value of '" + key + "'");
            value = s.substr(k + 1, close - k - 1);
            k = close + 1;
        } else {
            const std::size_t v0 = k;
            while (k < s.size() && !std::isspace(static_cast<unsigned char>(s[k])))
                ++k;
            value = s.substr(v0, k - v0);
        }
        kv[key] = value;
    }
    return kv;
}

void finish_import(Packing& p, const std::string& path, const std::string& what) {
    const std::size_t n = p.r.size();
    if (p.v.size() != n) p.v.assign(n, Vec3::Zero());
    if (p.omega.size() != n) p.omega.assign(n, Vec3::Zero());
    p.recipe = "imported from " + what + " " + path;
    // Checked before the overlap search: a NaN or a 1e300 reaching the cell binning of
    // analysis/ is an out-of-bounds access, not an error message.
    validate_packing(p, path);
    p.contacts.clear(); // text formats store none: only the overlaps are checked
    check_geometry_on_entry(p, path);
    rebuild_contacts(p, path);
}

std::string extension(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
    return e;
}

} // namespace

std::string format_name(Format f) {
    switch (f) {
    case Format::h5:
        return "h5";
    case Format::lammps_data:
        return "lammps-data";
    case Format::lammps_dump:
        return "lammps-dump";
    case Format::vtu:
        return "vtu";
    case Format::xyz:
        return "xyz";
    }
    return "?";
}

Format format_from_name(const std::string& name) {
    if (name == "h5" || name == "hdf5") return Format::h5;
    if (name == "lammps-data" || name == "data") return Format::lammps_data;
    if (name == "lammps-dump" || name == "dump") return Format::lammps_dump;
    if (name == "vtu") return Format::vtu;
    if (name == "xyz" || name == "extxyz") return Format::xyz;
    throw FileError("unknown format '" + name +
                    "' (known: h5, lammps-data, lammps-dump, vtu, xyz)");
}

std::optional<Format> format_from_extension(const std::string& path) {
    const std::string e = extension(path);
    if (e == ".h5" || e == ".hdf5") return Format::h5;
    if (e == ".data" || e == ".lmp") return Format::lammps_data;
    if (e == ".dump" || e == ".lammpstrj") return Format::lammps_dump;
    if (e == ".vtu") return Format::vtu;
    if (e == ".xyz" || e == ".extxyz") return Format::xyz;
    return std::nullopt;
}

bool readable(Format f) {
    return f != Format::vtu;
}

void rebuild_contacts(Packing& p, const std::string& path) {
    p.contacts.clear();
    if (p.r.empty()) return;
    try {
        contact::contacts_from_overlaps(p);
    } catch (const std::invalid_argument& e) {
        throw FileError(path + ": cannot find the contacts: " + e.what());
    }
}

// ---------------------------------------------------------------------------------- LAMMPS data

void write_lammps_data(const std::string& path, const Packing& p) {
    TextWriter o(path);
    o("LAMMPS data file (atom_style sphere, units lj, a = 1) written by granpack {}; granpack: "
      "{}\n\n",
      granpack::version, material_pairs(p));
    o("{} atoms\n1 atom types\n\n", p.size());
    o("0 {} xlo xhi\n0 {} ylo yhi\n0 {} zlo zhi\n\n", p.cell.L.x(), p.cell.L.y(), p.cell.L.z());
    o("Atoms # sphere\n\n");
    // mass 8 R^3 = density (4/3) pi R^3: density 6/pi for every sphere
    const double density = 6.0 / M_PI;
    const std::vector<std::int64_t> id = sphere_ids(p);
    for (std::size_t i = 0; i < p.size(); ++i)
        o("{} 1 {} {} {} {} {}\n", id[i], 2.0 * p.R[i], density, p.r[i].x(), p.r[i].y(),
          p.r[i].z());
    o("\nVelocities\n\n");
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3 v = i < p.v.size() ? p.v[i] : Vec3::Zero();
        const Vec3 w = i < p.omega.size() ? p.omega[i] : Vec3::Zero();
        o("{} {} {} {} {} {} {}\n", id[i], v.x(), v.y(), v.z(), w.x(), w.y(), w.z());
    }
    o.close();
}

Imported read_lammps_data(const std::string& path, const ImportOptions& opt) {
    TextReader rd(path);
    std::string line = rd.need("the title line");
    std::map<std::string, std::string> kv;
    if (const auto k = line.find("granpack:"); k != std::string::npos)
        kv = key_values(line.substr(k + 9), rd);

    long natoms = -1, ntypes = 1;
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    int have_box = 0;
    // Header: counts and box until the first section keyword.
    std::string section;
    while (rd.next(line)) {
        const std::string s = strip_comment(line);
        if (blank(s)) continue;
        const auto t = split(s);
        const std::string first = t[0];
        if (std::isalpha(static_cast<unsigned char>(first[0]))) {
            section = first;
            if (!(t.size() == 1 || (t.size() == 1 && first == "Atoms"))) {
                if (t.size() != 1) rd.fail("section header '" + s + "' has extra words");
            }
            // The style hint after '#' must be sphere when given.
            if (first == "Atoms") {
                const auto hash = line.find('#');
                if (hash != std::string::npos) {
                    const auto hint = split(line.substr(hash + 1));
                    if (!hint.empty() && hint[0] != "sphere")
                        rd.fail("atom style '" + hint[0] + "': only atom_style sphere is read");
                }
            }
            break;
        }
        auto ends_with = [&](std::initializer_list<const char*> words) {
            if (t.size() < words.size() + 1) return false;
            std::size_t k = t.size() - words.size();
            for (const char* w : words)
                if (t[k++] != w) return false;
            return true;
        };
        if (ends_with({"xlo", "xhi"}) || ends_with({"ylo", "yhi"}) || ends_with({"zlo", "zhi"})) {
            if (t.size() != 4) rd.fail("box line must read 'lo hi xlo xhi'");
            const int a = t[2][0] - 'x';
            lo[a] = rd.number(t[0], "box bound");
            hi[a] = rd.number(t[1], "box bound");
            if (!(hi[a] > lo[a])) rd.fail("box bounds must satisfy lo < hi");
            have_box |= 1 << a;
        } else if (ends_with({"xy", "xz", "yz"})) {
            rd.fail("triclinic box (xy xz yz): only orthogonal periodic boxes are read");
        } else if (ends_with({"atoms"}) && t.size() == 2) {
            natoms = rd.integer(t[0], "number of atoms");
            if (natoms < 0) rd.fail("number of atoms must be >= 0");
        } else if (ends_with({"atom", "types"}) && t.size() == 3) {
            ntypes = rd.integer(t[0], "number of atom types");
        } else if (ends_with({"bonds"}) || ends_with({"angles"}) || ends_with({"dihedrals"}) ||
                   ends_with({"impropers"}) || ends_with({"types"}) || ends_with({"ellipsoids"}) ||
                   ends_with({"lines"}) || ends_with({"triangles"}) || ends_with({"bodies"}) ||
                   ends_with({"extra", "bond", "per", "atom"}) ||
                   ends_with({"extra", "angle", "per", "atom"}) ||
                   ends_with({"extra", "special", "per", "atom"})) {
            // counts of things spheres do not have: nothing to read
        } else {
            rd.fail("unknown header line '" + s + "'");
        }
    }
    if (natoms < 0) rd.fail("no 'N atoms' line in the header");
    if (have_box != 7) rd.fail("the header lacks one of the xlo xhi, ylo yhi, zlo zhi lines");

    Packing p;
    p.cell.L = hi - lo;
    std::vector<long> ids;
    std::vector<Vec3> x;
    std::vector<double> R;
    std::map<long, std::pair<Vec3, Vec3>> vel;
    bool have_atoms = false;
    auto read_entries = [&](long count, auto&& row) {
        long done = 0;
        while (done < count) {
            const std::string s =
                strip_comment(rd.need(std::to_string(count) + " lines of " + section));
            if (blank(s)) continue;
            row(split(s));
            ++done;
        }
    };
    while (!section.empty()) {
        if (section == "Atoms") {
            have_atoms = true;
            read_entries(natoms, [&](const std::vector<std::string>& t) {
                if (t.size() != 7 && t.size() != 10)
                    rd.fail("atom line has " + std::to_string(t.size()) +
                            " columns; atom_style sphere needs 7 (id type diameter density x y "
                            "z) or 10 (with image flags)");
                ids.push_back(rd.integer(t[0], "atom id"));
                const long type = rd.integer(t[1], "atom type");
                if (type < 1 || type > ntypes)
                    rd.fail("atom type out of range 1.." + std::to_string(ntypes));
                const double d = rd.number(t[2], "diameter");
                if (!(d > 0.0))
                    rd.fail("diameter must be positive (point particles are not spheres)");
                R.push_back(0.5 * d);
                x.emplace_back(rd.number(t[4], "x"), rd.number(t[5], "y"), rd.number(t[6], "z"));
                for (int a = 0; a < 3; ++a)
                    if (far_outside(x.back()[a], lo[a], p.cell.L[a]))
                        rd.fail(fmt::format("{} = {} lies more than {} cell lengths outside the "
                                            "box [{}, {}]",
                                            "xyz"[a], x.back()[a], kMaxImagesOutside, lo[a],
                                            hi[a]));
            });
        } else if (section == "Velocities") {
            read_entries(natoms, [&](const std::vector<std::string>& t) {
                if (t.size() != 7)
                    rd.fail("velocity line has " + std::to_string(t.size()) +
                            " columns; atom_style sphere needs 7 (id vx vy vz wx wy wz)");
                const long id = rd.integer(t[0], "atom id");
                vel[id] = {
                    Vec3(rd.number(t[1], "vx"), rd.number(t[2], "vy"), rd.number(t[3], "vz")),
                    Vec3(rd.number(t[4], "wx"), rd.number(t[5], "wy"), rd.number(t[6], "wz"))};
            });
        } else if (section == "Masses") {
            read_entries(ntypes, [&](const std::vector<std::string>& t) {
                if (t.size() != 2) rd.fail("mass line must read 'type mass'");
            });
        } else {
            rd.fail("section '" + section + "' is not read (only Atoms, Velocities, Masses)");
        }
        section.clear();
        while (rd.next(line)) {
            const std::string s = strip_comment(line);
            if (blank(s)) continue;
            const auto t = split(s);
            if (t.size() != 1 || !std::isalpha(static_cast<unsigned char>(t[0][0])))
                rd.fail("expected a section keyword, found '" + s + "'");
            section = t[0];
            break;
        }
    }
    if (!have_atoms) rd.fail("no Atoms section");

    std::vector<std::size_t> order(ids.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return ids[a] < ids[b]; });
    for (std::size_t k = 1; k < order.size(); ++k)
        if (ids[order[k]] == ids[order[k - 1]])
            rd.fail("atom id " + std::to_string(ids[order[k]]) + " appears twice in Atoms");
    for (std::size_t k : order) {
        Vec3 r;
        for (int a = 0; a < 3; ++a)
            r[a] = wrap_coordinate(x[k][a], lo[a], p.cell.L[a]);
        p.r.push_back(r);
        p.R.push_back(R[k]);
        const auto it = vel.find(ids[k]);
        p.v.push_back(it == vel.end() ? Vec3::Zero() : it->second.first);
        p.omega.push_back(it == vel.end() ? Vec3::Zero() : it->second.second);
    }
    std::vector<long> sorted_ids;
    for (std::size_t k : order)
        sorted_ids.push_back(ids[k]);
    keep_ids(p, sorted_ids);
    apply_material(p, kv, opt, rd);
    finish_import(p, path, "LAMMPS data file");
    return Imported{std::move(p), false, Format::lammps_data};
}

// ---------------------------------------------------------------------------------- extended XYZ

void write_xyz(const std::string& path, const Packing& p) {
    TextWriter o(path);
    o("{}\n", p.size());
    o("Lattice=\"{} 0 0 0 {} 0 0 0 {}\" Properties=species:S:1:pos:R:3:radius:R:1:velo:R:3:"
      "omega:R:3 pbc=\"T T T\" {}\n",
      p.cell.L.x(), p.cell.L.y(), p.cell.L.z(), material_pairs(p));
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3 v = i < p.v.size() ? p.v[i] : Vec3::Zero();
        const Vec3 w = i < p.omega.size() ? p.omega[i] : Vec3::Zero();
        o("G {} {} {} {} {} {} {} {} {} {}\n", p.r[i].x(), p.r[i].y(), p.r[i].z(), p.R[i], v.x(),
          v.y(), v.z(), w.x(), w.y(), w.z());
    }
    o.close();
}

Imported read_xyz(const std::string& path, const ImportOptions& opt) {
    TextReader rd(path);
    Packing chosen;
    std::map<std::string, std::string> chosen_kv;
    int index = 0;
    bool have = false;
    std::string line;
    while (rd.next(line)) {
        if (blank(line)) continue;
        const auto head = split(line);
        if (head.size() != 1) rd.fail("expected the number of atoms alone on the line");
        const long n = rd.integer(head[0], "number of atoms");
        if (n < 0) rd.fail("number of atoms must be >= 0");
        const std::string comment = rd.need("the comment line (Lattice=... Properties=...)");
        const auto kv = key_values(comment, rd);
        const auto lat = kv.find("Lattice");
        if (lat == kv.end()) rd.fail("no Lattice=\"...\": a periodic cell is needed");
        const auto lv = split(lat->second);
        if (lv.size() != 9) rd.fail("Lattice must hold 9 numbers");
        Packing p;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) {
                const double c = rd.number(lv[3 * a + b], "lattice component");
                if (a == b)
                    p.cell.L[a] = c;
                else if (c != 0.0)
                    rd.fail("non-orthogonal Lattice: only rectangular cells are read");
            }
        for (int a = 0; a < 3; ++a)
            if (!(p.cell.L[a] > 0.0)) rd.fail("Lattice lengths must be positive");
        const auto props = kv.find("Properties");
        if (props == kv.end()) rd.fail("no Properties=...");
        // name:type:count triples; columns of each property
        std::vector<std::string> parts;
        {
            std::string s = props->second, cur;
            for (char c : s) {
                if (c == ':') {
                    parts.push_back(cur);
                    cur.clear();
                } else {
                    cur += c;
                }
            }
            parts.push_back(cur);
        }
        if (parts.size() % 3 != 0) rd.fail("Properties must be name:type:count triples");
        int col = 0, c_pos = -1, c_rad = -1, c_vel = -1, c_omega = -1;
        for (std::size_t k = 0; k < parts.size(); k += 3) {
            const std::string& name = parts[k];
            const long count = rd.integer(parts[k + 2], "property column count");
            if (count < 1) rd.fail("property '" + name + "' has no columns");
            // bounded so that the column sum cannot overflow
            if (count > 1000 || col > 100000)
                rd.fail("property '" + name + "' has " + std::to_string(count) +
                        " columns: too many");
            const bool real = parts[k + 1] == "R";
            if (name == "pos" && real && count == 3)
                c_pos = col;
            else if ((name == "radius" || name == "radii") && real && count == 1)
                c_rad = col;
            else if ((name == "velo" || name == "vel" || name == "velocities") && real &&
                     count == 3)
                c_vel = col;
            else if (name == "omega" && real && count == 3)
                c_omega = col;
            else if (name == "pos" || name == "radius" || name == "radii")
                rd.fail("property '" + name + "' must be real with " + (name == "pos" ? "3" : "1") +
                        " column(s)");
            col += static_cast<int>(count);
        }
        if (c_pos < 0) rd.fail("Properties lack pos:R:3");
        if (c_rad < 0) rd.fail("Properties lack radius:R:1 (spheres need radii)");
        for (long i = 0; i < n; ++i) {
            const auto t = split(rd.need("an atom line"));
            if (static_cast<int>(t.size()) != col)
                rd.fail("atom line has " + std::to_string(t.size()) + " columns, Properties give " +
                        std::to_string(col));
            Vec3 r;
            for (int a = 0; a < 3; ++a) {
                const double xa = rd.number(t[c_pos + a], "position");
                if (far_outside(xa, 0.0, p.cell.L[a]))
                    rd.fail(fmt::format("position {} = {} lies more than {} cell lengths outside "
                                        "the Lattice [0, {}]",
                                        "xyz"[a], xa, kMaxImagesOutside, p.cell.L[a]));
                r[a] = wrap_coordinate(xa, 0.0, p.cell.L[a]);
            }
            p.r.push_back(r);
            const double R = rd.number(t[c_rad], "radius");
            if (!(R > 0.0)) rd.fail("radius must be positive");
            p.R.push_back(R);
            if (c_vel >= 0)
                p.v.emplace_back(rd.number(t[c_vel], "velocity"),
                                 rd.number(t[c_vel + 1], "velocity"),
                                 rd.number(t[c_vel + 2], "velocity"));
            if (c_omega >= 0)
                p.omega.emplace_back(rd.number(t[c_omega], "omega"),
                                     rd.number(t[c_omega + 1], "omega"),
                                     rd.number(t[c_omega + 2], "omega"));
        }
        if (opt.frame < 0 || index == opt.frame) {
            chosen = std::move(p);
            chosen_kv = kv;
            have = true;
        }
        ++index;
        if (opt.frame >= 0 && index > opt.frame) break;
    }
    if (!have)
        throw FileError(path + ": no frame " +
                        (opt.frame < 0 ? std::string("at all") : std::to_string(opt.frame)) +
                        " (file has " + std::to_string(index) + ")");
    apply_material(chosen, chosen_kv, opt, rd);
    finish_import(chosen, path, "extended XYZ");
    return Imported{std::move(chosen), false, Format::xyz};
}

// ---------------------------------------------------------------------------------- VTK XML

SphereFields sphere_fields(const Packing& p) {
    SphereFields f;
    const analysis::Backbone bb = analysis::find_backbone(p);
    f.coordination = bb.backbone_contacts;
    f.rattler = bb.rattler;
    f.contact_in_backbone = bb.contact_in_backbone;
    f.Q6.assign(p.size(), 0.0);
    try {
        f.Q6 = analysis::bond_order(p, 1.4).Q6;
    } catch (const std::invalid_argument&) {
        // cell below 2 d_c: Q6 stays 0 (documented)
    }
    return f;
}

void write_vtu(const std::string& path, const Packing& p, const SphereFields& f) {
    const std::size_t n = p.size();
    if (f.coordination.size() != n || f.rattler.size() != n || f.Q6.size() != n)
        throw FileError(path + ": sphere fields do not match the packing (" + std::to_string(n) +
                        " spheres)");
    // Points: the n centres, then an image of j for each contact crossing the cell boundary.
    std::vector<Vec3> points(p.r.begin(), p.r.end());
    std::vector<std::size_t> sphere_of(n);
    std::iota(sphere_of.begin(), sphere_of.end(), 0);
    std::vector<std::size_t> line_end(p.contacts.size());
    for (std::size_t k = 0; k < p.contacts.size(); ++k) {
        const auto& c = p.contacts[k];
        const Vec3 rj = p.r[c.i] + p.cell.branch(p.r[c.i], p.r[c.j]);
        if ((rj - p.r[c.j]).norm() < 1e-9 * p.cell.L.maxCoeff()) {
            line_end[k] = static_cast<std::size_t>(c.j);
        } else {
            line_end[k] = points.size();
            points.push_back(rj);
            sphere_of.push_back(static_cast<std::size_t>(c.j));
        }
    }
    const std::size_t np = points.size(), nc = n + p.contacts.size();
    TextWriter o(path);
    o("<?xml version=\"1.0\"?>\n");
    o("<!-- granpack {}: spheres (points 0..{}) and contact network; reduced units a = 1 -->\n",
      granpack::version, n == 0 ? 0 : n - 1);
    o("<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n<UnstructuredGrid>\n");
    o("<FieldData>\n<DataArray type=\"Float64\" Name=\"cell_lengths\" NumberOfTuples=\"3\" "
      "format=\"ascii\">\n{} {} {}\n</DataArray>\n</FieldData>\n",
      p.cell.L.x(), p.cell.L.y(), p.cell.L.z());
    o("<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", np, nc);
    o("<PointData Scalars=\"radius\" Vectors=\"velocity\">\n");
    auto array = [&](const char* type, const char* name, int comps, auto&& value) {
        o("<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">\n", type,
          name, comps);
        for (std::size_t k = 0; k < np; ++k)
            value(sphere_of[k], k);
        o("</DataArray>\n");
    };
    array("Float64", "radius", 1, [&](std::size_t i, std::size_t) { o("{}\n", p.R[i]); });
    array("Float64", "velocity", 3, [&](std::size_t i, std::size_t) {
        const Vec3 v = i < p.v.size() ? p.v[i] : Vec3::Zero();
        o("{} {} {}\n", v.x(), v.y(), v.z());
    });
    array("Int32", "coordination", 1,
          [&](std::size_t i, std::size_t) { o("{}\n", f.coordination[i]); });
    array("UInt8", "rattler", 1,
          [&](std::size_t i, std::size_t) { o("{}\n", f.rattler[i] ? 1 : 0); });
    array("Float64", "Q6", 1, [&](std::size_t i, std::size_t) { o("{}\n", f.Q6[i]); });
    array("Int32", "sphere", 1, [&](std::size_t i, std::size_t) { o("{}\n", i); });
    array("UInt8", "image", 1, [&](std::size_t, std::size_t k) { o("{}\n", k >= n ? 1 : 0); });
    o("</PointData>\n<CellData Scalars=\"normal_force\">\n");
    auto cell_array = [&](const char* type, const char* name, auto&& value) {
        o("<DataArray type=\"{}\" Name=\"{}\" format=\"ascii\">\n", type, name);
        for (std::size_t i = 0; i < n; ++i)
            o("0\n");
        for (std::size_t k = 0; k < p.contacts.size(); ++k)
            value(k);
        o("</DataArray>\n");
    };
    cell_array("Float64", "normal_force", [&](std::size_t k) { o("{}\n", p.contacts[k].N); });
    cell_array("Float64", "tangential_force",
               [&](std::size_t k) { o("{}\n", p.contacts[k].T.norm()); });
    cell_array("UInt8", "backbone", [&](std::size_t k) {
        o("{}\n", k < f.contact_in_backbone.size() && f.contact_in_backbone[k] ? 1 : 0);
    });
    o("</CellData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
      "format=\"ascii\">\n");
    for (const Vec3& r : points)
        o("{} {} {}\n", r.x(), r.y(), r.z());
    o("</DataArray>\n</Points>\n<Cells>\n");
    o("<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for (std::size_t i = 0; i < n; ++i)
        o("{}\n", i);
    for (std::size_t k = 0; k < p.contacts.size(); ++k)
        o("{} {}\n", p.contacts[k].i, line_end[k]);
    o("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for (std::size_t i = 1; i <= n; ++i)
        o("{}\n", i);
    for (std::size_t k = 1; k <= p.contacts.size(); ++k)
        o("{}\n", n + 2 * k);
    o("</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    // VTK_VERTEX = 1, VTK_LINE = 3
    for (std::size_t i = 0; i < n; ++i)
        o("1\n");
    for (std::size_t k = 0; k < p.contacts.size(); ++k)
        o("3\n");
    o("</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    o.close();
}

// ---------------------------------------------------------------------------------- dispatch

Imported read_any(const std::string& path, Format f, const ImportOptions& opt) {
    switch (f) {
    case Format::h5: {
        Packing p = read_packing(path);
        if (opt.kappa) p.material.kappa = *opt.kappa;
        if (opt.mu) p.material.mu = *opt.mu;
        if (opt.nu) p.material.nu = *opt.nu;
        if (opt.zeta) p.material.zeta = *opt.zeta;
        if (opt.pressure_kPa) p.pressure_kPa = *opt.pressure_kPa;
        return Imported{std::move(p), true, Format::h5};
    }
    case Format::lammps_data:
        return read_lammps_data(path, opt);
    case Format::lammps_dump:
        return read_lammps_dump(path, opt);
    case Format::xyz:
        return read_xyz(path, opt);
    case Format::vtu:
        break;
    }
    throw FileError(path + ": granpack writes .vtu files but does not read them");
}

Imported read_any(const std::string& path, const ImportOptions& opt) {
    const auto f = format_from_extension(path);
    if (!f)
        throw FileError(path + ": cannot tell the format from the extension '" + extension(path) +
                        "' (known: .h5 .data .lmp .dump .lammpstrj .xyz .extxyz)");
    return read_any(path, *f, opt);
}

void keep_ids(Packing& p, const std::vector<long>& ids) {
    p.id.clear();
    // Packing ids are positive; a file numbered from 0 (or below) keeps only its order.
    if (std::any_of(ids.begin(), ids.end(), [](long x) { return x < 1; })) return;
    p.id.assign(ids.begin(), ids.end());
    renumber_by_id(p); // already in id order: drops ids that are 1..n
}

Packing in_id_order(const Packing& p) {
    Packing q = p;
    renumber_by_id(q);
    return q;
}

void write_any(const std::string& path, const Packing& given, Format f) {
    if (f == Format::h5) {
        write_packing(path, given); // in the order md left them, with their ids
        return;
    }
    // The exchange formats list the spheres by id: the order they were made or imported in.
    const Packing p = in_id_order(given);
    switch (f) {
    case Format::h5:
        break;
    case Format::lammps_data:
        write_lammps_data(path, p);
        return;
    case Format::lammps_dump:
        write_lammps_dump(path, p);
        return;
    case Format::vtu:
        write_vtu(path, p, sphere_fields(p));
        return;
    case Format::xyz:
        write_xyz(path, p);
        return;
    }
}

} // namespace granpack::io
