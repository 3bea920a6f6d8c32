// io/ owns files: the HDF5 packing file (docs/FORMAT.md) and the exchange formats of
// docs/IMPORT_EXPORT.md. It reads and writes Packings and never decides physics.
#include "io/lammps_dump.hpp"

#include "io/text_file.hpp"
#include "io/validate.hpp"

#include <algorithm>
#include <numeric>

namespace granpack::io {

namespace {

/// One snapshot as written, in the dump's units and atom order.
struct Frame {
    long timestep = 0;
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    std::vector<long> id;
    std::vector<Vec3> x;
    std::vector<double> R;
    std::vector<long> line; ///< the line of each atom, for errors found after the frame is read
};

bool starts_with(const std::string& s, const char* prefix) {
    return s.rfind(prefix, 0) == 0;
}

/// The first token of a line that must hold a value.
std::string first_token(const TextReader& rd, const std::string& line, const char* what) {
    const auto t = split(line);
    if (t.empty()) rd.fail(std::string("expected ") + what);
    return t[0];
}

Frame read_frame(TextReader& rd, const std::string& first) {
    Frame f;
    if (!starts_with(first, "ITEM: TIMESTEP")) rd.fail("expected 'ITEM: TIMESTEP'");
    f.timestep = rd.integer(first_token(rd, rd.need("the timestep"), "the timestep"), "timestep");
    if (!starts_with(rd.need("'ITEM: NUMBER OF ATOMS'"), "ITEM: NUMBER OF ATOMS"))
        rd.fail("expected 'ITEM: NUMBER OF ATOMS'");
    const long natoms = rd.integer(
        first_token(rd, rd.need("the number of atoms"), "the number of atoms"), "number of atoms");
    if (natoms < 0) rd.fail("number of atoms must be >= 0");
    const std::string box = rd.need("'ITEM: BOX BOUNDS'");
    if (!starts_with(box, "ITEM: BOX BOUNDS")) rd.fail("expected 'ITEM: BOX BOUNDS'");
    if (box.find("xy") != std::string::npos)
        rd.fail("triclinic box: only orthogonal periodic boxes are supported");
    const auto flags = split(box.substr(16));
    for (const auto& flag : flags)
        if (flag != "pp") rd.fail("boundary '" + flag + "' is not periodic (need 'pp pp pp')");
    if (flags.size() != 3) rd.fail("expected three boundary flags 'pp pp pp'");
    for (int a = 0; a < 3; ++a) {
        const auto t = split(rd.need("box bounds"));
        if (t.size() < 2) rd.fail("box bounds must be two numbers lo < hi");
        f.lo[a] = rd.number(t[0], "box bound");
        f.hi[a] = rd.number(t[1], "box bound");
        if (!(f.hi[a] > f.lo[a])) rd.fail("box bounds must be two numbers lo < hi");
    }
    const std::string atoms = rd.need("'ITEM: ATOMS'");
    if (!starts_with(atoms, "ITEM: ATOMS")) rd.fail("expected 'ITEM: ATOMS ...'");
    const std::vector<std::string> cols = split(atoms.substr(11));
    auto col = [&](const char* name) {
        const auto it = std::find(cols.begin(), cols.end(), name);
        return it == cols.end() ? -1 : static_cast<int>(it - cols.begin());
    };
    const int cid = col("id");
    int cx = col("x"), cy = col("y"), cz = col("z");
    bool scaled = false;
    if (cx < 0 || cy < 0 || cz < 0) cx = col("xu"), cy = col("yu"), cz = col("zu");
    if (cx < 0 || cy < 0 || cz < 0) {
        cx = col("xs"), cy = col("ys"), cz = col("zs");
        scaled = true;
    }
    const int crad = col("radius");
    const int cdia = col("diameter");
    if (cid < 0) rd.fail("no 'id' column");
    if (cx < 0 || cy < 0 || cz < 0) rd.fail("no position columns (x y z, xu yu zu or xs ys zs)");
    if (crad < 0 && cdia < 0) rd.fail("no 'radius' or 'diameter' column");
    for (long a = 0; a < natoms; ++a) {
        const auto t = split(rd.need("an atom line"));
        if (t.size() < cols.size())
            rd.fail("atom line has " + std::to_string(t.size()) + " columns, expected " +
                    std::to_string(cols.size()));
        f.id.push_back(rd.integer(t[cid], "atom id"));
        Vec3 x(rd.number(t[cx], "position"), rd.number(t[cy], "position"),
               rd.number(t[cz], "position"));
        if (scaled) x = f.lo + x.cwiseProduct(f.hi - f.lo);
        for (int ax = 0; ax < 3; ++ax)
            if (far_outside(x[ax], f.lo[ax], f.hi[ax] - f.lo[ax]))
                rd.fail(fmt::format("position {} = {} lies more than {} cell lengths outside the "
                                    "box [{}, {}]",
                                    "xyz"[ax], x[ax], kMaxImagesOutside, f.lo[ax], f.hi[ax]));
        f.x.push_back(x);
        f.line.push_back(rd.line_number());
        const double R =
            crad >= 0 ? rd.number(t[crad], "radius") : 0.5 * rd.number(t[cdia], "diameter");
        if (!(R > 0.0)) rd.fail("radius must be positive");
        f.R.push_back(R);
    }
    return f;
}

} // namespace

LammpsDump read_lammps_dump_snapshot(const std::string& path, const ImportOptions& opt) {
    TextReader rd(path);
    std::string line;
    int index = 0;
    Frame chosen;
    bool have = false;
    while (rd.next(line)) {
        if (blank(line)) continue;
        Frame f = read_frame(rd, line);
        if (opt.frame < 0 || index == opt.frame) {
            chosen = std::move(f);
            have = true;
        }
        ++index;
        if (opt.frame >= 0 && index > opt.frame) break;
    }
    if (!have)
        throw FileError(path + ": no snapshot " +
                        (opt.frame < 0 ? std::string("at all") : std::to_string(opt.frame)) +
                        " (file has " + std::to_string(index) + ")");
    const std::size_t n = chosen.id.size();
    if (n == 0) throw FileError(path + ": the snapshot has no atoms");

    LammpsDump out;
    out.timestep = chosen.timestep;
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return chosen.id[a] < chosen.id[b]; });
    for (std::size_t k = 1; k < n; ++k)
        if (chosen.id[order[k]] == chosen.id[order[k - 1]])
            throw FileError(fmt::format(
                "{}:{}: atom id {} appears twice in the snapshot (first "
                "on line {})",
                path, std::max(chosen.line[order[k]], chosen.line[order[k - 1]]),
                chosen.id[order[k]], std::min(chosen.line[order[k]], chosen.line[order[k - 1]])));
    // The mean diameter summed in file order (the order the dump gives, as before the move).
    double mean_d = 0.0;
    for (double R : chosen.R)
        mean_d += 2.0 * R;
    mean_d /= static_cast<double>(n);
    out.length_unit = mean_d;

    Packing& p = out.imported.packing;
    p.cell.L = (chosen.hi - chosen.lo) / mean_d;
    for (std::size_t k : order) {
        out.ids.push_back(chosen.id[k]);
        p.r.push_back(p.cell.wrap((chosen.x[k] - chosen.lo) / mean_d));
        p.R.push_back(chosen.R[k] / mean_d);
    }
    p.v.assign(n, Vec3::Zero());
    p.omega.assign(n, Vec3::Zero());
    keep_ids(p, out.ids);
    if (opt.kappa) p.material.kappa = *opt.kappa;
    if (opt.mu) p.material.mu = *opt.mu;
    if (opt.nu) p.material.nu = *opt.nu;
    if (opt.zeta) p.material.zeta = *opt.zeta;
    p.pressure_kPa = opt.pressure_kPa ? *opt.pressure_kPa : 10.0;
    p.steps = static_cast<std::uint64_t>(std::max(0L, chosen.timestep));
    p.recipe =
        "imported from LAMMPS dump " + path + " (timestep " + std::to_string(chosen.timestep) + ")";
    // Checked before the overlap search (see io/validate.hpp).
    validate_packing(p, path);
    p.contacts.clear(); // text formats store none: only the overlaps are checked
    check_geometry_on_entry(p, path);
    rebuild_contacts(p, path);
    out.imported.tangential_forces_known = false;
    out.imported.format = Format::lammps_dump;
    return out;
}

Imported read_lammps_dump(const std::string& path, const ImportOptions& opt) {
    return read_lammps_dump_snapshot(path, opt).imported;
}

void write_lammps_dump(const std::string& path, const Packing& p) {
    TextWriter o(path);
    o("ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS pp pp pp\n", p.steps,
      p.size());
    o("0 {}\n0 {}\n0 {}\n", p.cell.L.x(), p.cell.L.y(), p.cell.L.z());
    o("ITEM: ATOMS id type x y z radius vx vy vz\n");
    const std::vector<std::int64_t> id = sphere_ids(p);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3 v = i < p.v.size() ? p.v[i] : Vec3::Zero();
        o("{} 1 {} {} {} {} {} {} {}\n", id[i], p.r[i].x(), p.r[i].y(), p.r[i].z(), p.R[i], v.x(),
          v.y(), v.z());
    }
    o.close();
}

} // namespace granpack::io
