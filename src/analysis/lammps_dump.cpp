#include "analysis/lammps_dump.hpp"

#include "contact/hertz_mindlin.hpp"
#include "contact/overlaps.hpp"

#include <algorithm>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace granpack::analysis {

namespace {

struct Frame {
    long timestep = 0;
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    std::vector<long> id;
    std::vector<Vec3> x;
    std::vector<double> R;
};

class Reader {
  public:
    explicit Reader(const std::string& path) : path_(path), in_(path) {
        if (!in_) throw std::runtime_error(path + ": cannot open file");
    }
    bool next(std::string& line) {
        if (!std::getline(in_, line)) return false;
        ++line_;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        return true;
    }
    std::string need(const char* what) {
        std::string line;
        if (!next(line)) fail(std::string("unexpected end of file, expected ") + what);
        return line;
    }
    [[noreturn]] void fail(const std::string& why) const {
        throw std::runtime_error(path_ + ":" + std::to_string(line_) + ": " + why);
    }

  private:
    std::string path_;
    std::ifstream in_;
    long line_ = 0;
};

bool starts_with(const std::string& s, const char* prefix) {
    return s.rfind(prefix, 0) == 0;
}

Frame read_frame(Reader& rd, const std::string& first) {
    Frame f;
    if (!starts_with(first, "ITEM: TIMESTEP")) rd.fail("expected 'ITEM: TIMESTEP'");
    {
        std::istringstream s(rd.need("the timestep"));
        if (!(s >> f.timestep)) rd.fail("timestep is not an integer");
    }
    if (!starts_with(rd.need("'ITEM: NUMBER OF ATOMS'"), "ITEM: NUMBER OF ATOMS"))
        rd.fail("expected 'ITEM: NUMBER OF ATOMS'");
    long natoms = 0;
    {
        std::istringstream s(rd.need("the number of atoms"));
        if (!(s >> natoms) || natoms < 0) rd.fail("number of atoms is not a non-negative integer");
    }
    const std::string box = rd.need("'ITEM: BOX BOUNDS'");
    if (!starts_with(box, "ITEM: BOX BOUNDS")) rd.fail("expected 'ITEM: BOX BOUNDS'");
    if (box.find("xy") != std::string::npos)
        rd.fail("triclinic box: only orthogonal periodic boxes are supported");
    {
        std::istringstream s(box.substr(16));
        std::string flag;
        int k = 0;
        while (s >> flag) {
            if (flag != "pp") rd.fail("boundary '" + flag + "' is not periodic (need 'pp pp pp')");
            ++k;
        }
        if (k != 3) rd.fail("expected three boundary flags 'pp pp pp'");
    }
    for (int a = 0; a < 3; ++a) {
        std::istringstream s(rd.need("box bounds"));
        if (!(s >> f.lo[a] >> f.hi[a]) || !(f.hi[a] > f.lo[a]))
            rd.fail("box bounds must be two numbers lo < hi");
    }
    const std::string atoms = rd.need("'ITEM: ATOMS'");
    if (!starts_with(atoms, "ITEM: ATOMS")) rd.fail("expected 'ITEM: ATOMS ...'");
    std::vector<std::string> cols;
    {
        std::istringstream s(atoms.substr(11));
        for (std::string c; s >> c;)
            cols.push_back(c);
    }
    auto col = [&](std::initializer_list<const char*> names) {
        for (const char* nm : names) {
            const auto it = std::find(cols.begin(), cols.end(), nm);
            if (it != cols.end()) return static_cast<int>(it - cols.begin());
        }
        return -1;
    };
    const int cid = col({"id"});
    int cx = col({"x"}), cy = col({"y"}), cz = col({"z"});
    bool scaled = false;
    if (cx < 0 || cy < 0 || cz < 0) {
        cx = col({"xu"}), cy = col({"yu"}), cz = col({"zu"});
    }
    if (cx < 0 || cy < 0 || cz < 0) {
        cx = col({"xs"}), cy = col({"ys"}), cz = col({"zs"});
        scaled = true;
    }
    const int crad = col({"radius"});
    const int cdia = col({"diameter"});
    if (cid < 0) rd.fail("no 'id' column");
    if (cx < 0 || cy < 0 || cz < 0) rd.fail("no position columns (x y z, xu yu zu or xs ys zs)");
    if (crad < 0 && cdia < 0) rd.fail("no 'radius' or 'diameter' column");
    const int need_cols = static_cast<int>(cols.size());
    std::vector<std::string> tok(need_cols);
    for (long a = 0; a < natoms; ++a) {
        std::istringstream s(rd.need("an atom line"));
        int k = 0;
        for (; k < need_cols && (s >> tok[k]); ++k) {
        }
        if (k < need_cols)
            rd.fail("atom line has " + std::to_string(k) + " columns, expected " +
                    std::to_string(need_cols));
        try {
            f.id.push_back(std::stol(tok[cid]));
            Vec3 x(std::stod(tok[cx]), std::stod(tok[cy]), std::stod(tok[cz]));
            if (scaled) x = f.lo + x.cwiseProduct(f.hi - f.lo);
            f.x.push_back(x);
            const double R = crad >= 0 ? std::stod(tok[crad]) : 0.5 * std::stod(tok[cdia]);
            if (!(R > 0.0)) rd.fail("radius must be positive");
            f.R.push_back(R);
        } catch (const std::invalid_argument&) {
            rd.fail("a number could not be read");
        } catch (const std::out_of_range&) {
            rd.fail("a number is out of range");
        }
    }
    return f;
}

} // namespace

ImportedPacking read_lammps_dump(const std::string& path, const LammpsImportOptions& opt) {
    Reader rd(path);
    std::string line;
    int index = 0;
    Frame chosen;
    bool have = false;
    while (rd.next(line)) {
        if (line.find_first_not_of(" \t") == std::string::npos) continue;
        Frame f = read_frame(rd, line);
        if (opt.frame < 0 || index == opt.frame) {
            chosen = std::move(f);
            have = true;
        }
        ++index;
        if (opt.frame >= 0 && index > opt.frame) break;
    }
    if (!have)
        throw std::runtime_error(
            path + ": no snapshot " +
            (opt.frame < 0 ? std::string("at all") : std::to_string(opt.frame)) + " (file has " +
            std::to_string(index) + ")");
    const std::size_t n = chosen.id.size();
    if (n == 0) throw std::runtime_error(path + ": the snapshot has no atoms");

    ImportedPacking out;
    out.timestep = chosen.timestep;
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return chosen.id[a] < chosen.id[b]; });
    double mean_d = 0.0;
    for (double R : chosen.R)
        mean_d += 2.0 * R;
    mean_d /= static_cast<double>(n);
    out.length_unit = mean_d;

    Packing& p = out.packing;
    p.cell.L = (chosen.hi - chosen.lo) / mean_d;
    for (std::size_t k : order) {
        out.ids.push_back(chosen.id[k]);
        p.r.push_back(p.cell.wrap((chosen.x[k] - chosen.lo) / mean_d));
        p.R.push_back(chosen.R[k] / mean_d);
    }
    p.v.assign(n, Vec3::Zero());
    p.omega.assign(n, Vec3::Zero());
    p.material = opt.material;
    p.pressure_kPa = opt.pressure_kPa;
    p.recipe =
        "imported from LAMMPS dump " + path + " (timestep " + std::to_string(chosen.timestep) + ")";

    contact::contacts_from_overlaps(p);
    return out;
}

} // namespace granpack::analysis
