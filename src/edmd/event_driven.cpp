// edmd/ owns event-driven hard-sphere dynamics (MODEL.md section 5) and its stages.
// It may call geometry/ only.
#include "edmd/event_driven.hpp"

#include "geometry/pair_search.hpp"

#include <algorithm>
#if defined(__x86_64__) && defined(__GNUC__) && !defined(GRANPACK_EDMD_NO_SIMD)
#include <immintrin.h>
#define GRANPACK_EDMD_AVX2 1
#endif
#include <stdexcept>
#include <string>

namespace granpack::edmd {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

#ifdef GRANPACK_EDMD_AVX2
// The fixed-radius pair test of EventDriven::predict for four neighbours at a time (AVX2, no
// FMA: every lane performs exactly the scalar loop's operations in the same order, so the
// result is bit-identical). `sphere`: the spheres as 8 doubles each (x[3], t, v[3], R0);
// `list`: ni (j, image) pairs; `image`: the 27 translations padded to 4 doubles; xi, vi, R0i:
// sphere i at time now. The filter C < 2|B| tau_best is applied per group of four with the
// group's starting tau_best (a superset, as tau_best only falls) and then lane by lane in
// list order with the running one, exactly as the scalar loop does. Returns how many
// neighbours it handled (all of them); the last group is padded with sphere i itself, whose
// B = 0 exactly (dr = 0, dv = 0) keeps it out.
// 4 rows of 4 doubles -> 4 columns.
__attribute__((target("avx2"), always_inline)) inline void
transpose4(const double* r0, const double* r1, const double* r2, const double* r3, __m256d& c0,
           __m256d& c1, __m256d& c2, __m256d& c3) {
    const __m256d a0 = _mm256_loadu_pd(r0), a1 = _mm256_loadu_pd(r1);
    const __m256d a2 = _mm256_loadu_pd(r2), a3 = _mm256_loadu_pd(r3);
    const __m256d t0 = _mm256_unpacklo_pd(a0, a1); // a0[0] a1[0] a0[2] a1[2]
    const __m256d t1 = _mm256_unpackhi_pd(a0, a1); // a0[1] a1[1] a0[3] a1[3]
    const __m256d t2 = _mm256_unpacklo_pd(a2, a3);
    const __m256d t3 = _mm256_unpackhi_pd(a2, a3);
    c0 = _mm256_permute2f128_pd(t0, t2, 0x20);
    c1 = _mm256_permute2f128_pd(t1, t3, 0x20);
    c2 = _mm256_permute2f128_pd(t0, t2, 0x31);
    c3 = _mm256_permute2f128_pd(t1, t3, 0x31);
}

__attribute__((target("avx2"))) int pair_test_avx2(const double* sphere, int i, const int* list,
                                                   int ni, const double (*image)[4], double now,
                                                   const double xi[3], const double vi[3],
                                                   double R0i, double& tau_best, int& j_best) {
    const __m256d vnow = _mm256_set1_pd(now);
    const __m256d xi0 = _mm256_set1_pd(xi[0]), xi1 = _mm256_set1_pd(xi[1]),
                  xi2 = _mm256_set1_pd(xi[2]);
    const __m256d vi0 = _mm256_set1_pd(vi[0]), vi1 = _mm256_set1_pd(vi[1]),
                  vi2 = _mm256_set1_pd(vi[2]);
    const __m256d r0i = _mm256_set1_pd(R0i), zero = _mm256_setzero_pd(), m2 = _mm256_set1_pd(-2.0);
    alignas(32) double bs[4], cs[4], ds[4];
    int tail[8];
    for (int k = 0; k < ni; k += 4) {
        const int* e = list + 2 * k;
        if (k + 4 > ni) { // the last, partial group
            for (int q = 0; q < 4; ++q) {
                tail[2 * q] = k + q < ni ? e[2 * q] : i;
                tail[2 * q + 1] = k + q < ni ? e[2 * q + 1] : 13;
            }
            e = tail;
        }
        const double* p0 = sphere + 8 * static_cast<std::ptrdiff_t>(e[0]);
        const double* p1 = sphere + 8 * static_cast<std::ptrdiff_t>(e[2]);
        const double* p2 = sphere + 8 * static_cast<std::ptrdiff_t>(e[4]);
        const double* p3 = sphere + 8 * static_cast<std::ptrdiff_t>(e[6]);
        __m256d X0, X1, X2, T, V0, V1, V2, R0, I0, I1, I2, I3;
        transpose4(p0, p1, p2, p3, X0, X1, X2, T);
        transpose4(p0 + 4, p1 + 4, p2 + 4, p3 + 4, V0, V1, V2, R0);
        transpose4(image[e[1]], image[e[3]], image[e[5]], image[e[7]], I0, I1, I2, I3);
        const __m256d dt = _mm256_sub_pd(vnow, T);
        const __m256d dv0 = _mm256_sub_pd(V0, vi0), dv1 = _mm256_sub_pd(V1, vi1),
                      dv2 = _mm256_sub_pd(V2, vi2);
        const __m256d dr0 =
            _mm256_sub_pd(_mm256_add_pd(_mm256_add_pd(X0, _mm256_mul_pd(V0, dt)), I0), xi0);
        const __m256d dr1 =
            _mm256_sub_pd(_mm256_add_pd(_mm256_add_pd(X1, _mm256_mul_pd(V1, dt)), I1), xi1);
        const __m256d dr2 =
            _mm256_sub_pd(_mm256_add_pd(_mm256_add_pd(X2, _mm256_mul_pd(V2, dt)), I2), xi2);
        const __m256d s = _mm256_add_pd(r0i, R0);
        const __m256d b =
            _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dr0, dv0), _mm256_mul_pd(dr1, dv1)),
                          _mm256_mul_pd(dr2, dv2));
        const __m256d a =
            _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dv0, dv0), _mm256_mul_pd(dv1, dv1)),
                          _mm256_mul_pd(dv2, dv2));
        const __m256d c = _mm256_sub_pd(
            _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dr0, dr0), _mm256_mul_pd(dr1, dr1)),
                          _mm256_mul_pd(dr2, dr2)),
            _mm256_mul_pd(s, s));
        const __m256d d = _mm256_sub_pd(_mm256_mul_pd(b, b), _mm256_mul_pd(a, c));
        const __m256d bound = _mm256_mul_pd(_mm256_mul_pd(m2, b), _mm256_set1_pd(tau_best));
        const __m256d ok = _mm256_and_pd(
            _mm256_and_pd(_mm256_cmp_pd(b, zero, _CMP_LT_OQ), _mm256_cmp_pd(c, bound, _CMP_LT_OQ)),
            _mm256_cmp_pd(d, zero, _CMP_GE_OQ));
        int mask = _mm256_movemask_pd(ok);
        if (mask == 0) continue; // the common case: no lane can beat tau_best
        _mm256_store_pd(bs, b);
        _mm256_store_pd(cs, c);
        _mm256_store_pd(ds, d);
        for (; mask != 0; mask &= mask - 1) {
            const int q = __builtin_ctz(static_cast<unsigned>(mask));
            const double bq = bs[q], cq = cs[q];
            if (!(cq < -2.0 * bq * tau_best)) continue;
            const double tau = cq <= 0.0 ? 0.0 : cq / (std::sqrt(ds[q]) - bq);
            if (tau < tau_best) {
                tau_best = tau;
                j_best = e[2 * q];
            }
        }
    }
    return ni;
}

const bool kHasAvx2 = __builtin_cpu_supports("avx2");
#endif
} // namespace

double max_relative_overlap(const Packing& p) {
    double worst = -kInf;
    const double rc = 2.0 * p.max_radius();
    for_each_pair_within(p.cell, p.r, rc, [&](int i, int j, const Vec3& rij) {
        const double s = p.R[i] + p.R[j];
        worst = std::max(worst, (s - rij.norm()) / s);
    });
    return worst == -kInf ? -1.0 : worst;
}

bool has_overlap(const Packing& p, double tolerance) {
    return max_relative_overlap(p) > tolerance;
}

EventDriven::EventDriven(const Packing& p, double max_contact_diameter, double skin) : skin_(skin) {
    const int n = static_cast<int>(p.size());
    if (p.R.size() != p.size()) throw std::invalid_argument("EventDriven: radii missing");
    if (!(skin > 0.0)) throw std::invalid_argument("EventDriven: skin must be positive");
    const double overlap = max_relative_overlap(p);
    if (overlap > 1e-10)
        throw std::invalid_argument("EventDriven: spheres overlap by " + std::to_string(overlap) +
                                    " of their contact distance; hard spheres need none");
    for (int a = 0; a < 3; ++a)
        L_[a] = p.cell.L[a];
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                double* im = image_[(dx + 1) + 3 * (dy + 1) + 9 * (dz + 1)];
                im[0] = dx * L_[0];
                im[1] = dy * L_[1];
                im[2] = dz * L_[2];
                im[3] = 0.0;
            }
    sphere_.resize(n);
    bound_.resize(n);
    mass_.resize(n);
    double Rmax = 0.0;
    for (int i = 0; i < n; ++i) {
        const Vec3 r = p.cell.wrap(p.r[i]);
        const Vec3 v = p.v.size() == p.size() ? p.v[i] : Vec3::Zero();
        Sphere& s = sphere_[i];
        for (int a = 0; a < 3; ++a) {
            s.x[a] = r[a];
            s.v[a] = v[a];
        }
        s.t = 0.0;
        s.R0 = p.R[i];
        mass_[i] = p.mass(i);
        Rmax = std::max(Rmax, s.R0);
    }
    count_.assign(n, 0);
    id_.resize(n);
    for (int i = 0; i < n; ++i)
        id_[i] = i;
    event_.assign(n, Event{kNone, 0});
    while (leaves_ < n)
        leaves_ *= 2;
    tree_.assign(2 * static_cast<std::size_t>(leaves_), Node{kInf, 0});
    for (int k = 0; k < leaves_; ++k)
        tree_[leaves_ + k].i = k; // padding leaves (k >= n) stay at +infinity
    mark_.assign(n, 0);
    ke_ = kinetic_energy();
    // Small cells (a few spheres across) cannot hold two grid cells of the default bounding
    // diameter: shrink the skin rather than refuse, down to 2 %.
    const double d_max = std::max(max_contact_diameter, 2.0 * Rmax);
    const double L_min = std::min({L_[0], L_[1], L_[2]});
    if (2.0 * (1.0 + skin_) * d_max > L_min) skin_ = std::max(0.02, L_min / (2.0 * d_max) - 1.0);
    full_rebuild((1.0 + skin_) * d_max);
}

const EventStats& EventDriven::stats() const {
    stats_.time = time();
    return stats_;
}

double EventDriven::kinetic_energy() const {
    double ke = 0.0;
    for (std::size_t i = 0; i < sphere_.size(); ++i) {
        const double* v = sphere_[i].v;
        ke += 0.5 * mass_[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    }
    return ke;
}

Vec3 EventDriven::momentum() const {
    Vec3 P = Vec3::Zero();
    for (std::size_t i = 0; i < sphere_.size(); ++i)
        P += mass_[i] * Vec3(sphere_[i].v[0], sphere_[i].v[1], sphere_[i].v[2]);
    return P;
}

double EventDriven::mean_diameter() const {
    double s = 0.0;
    for (const auto& sp : sphere_)
        s += 2.0 * sp.R0;
    return sphere_.empty() ? 0.0 : s / static_cast<double>(sphere_.size()) * contact_scale(now_);
}

double EventDriven::solid_fraction() const {
    double v = 0.0;
    for (const auto& sp : sphere_)
        v += 4.0 / 3.0 * M_PI * sp.R0 * sp.R0 * sp.R0;
    const double g = contact_scale(now_);
    return v * g * g * g / (L_[0] * L_[1] * L_[2]);
}

double EventDriven::time_to_solid_fraction(double phi) const {
    if (beta_ <= 0.0) return kInf;
    double v = 0.0;
    for (const auto& sp : sphere_)
        v += 4.0 / 3.0 * M_PI * sp.R0 * sp.R0 * sp.R0;
    const double phi0 = v / (L_[0] * L_[1] * L_[2]); // at the clock origin
    const double tau = (std::cbrt(phi / phi0) - 1.0) / beta_ - now_;
    return tau >= 0.0 ? tau : kInf;
}

double EventDriven::mean_neighbours() const {
    double s = 0.0;
    for (int k : list_size_)
        s += k;
    return list_size_.empty() ? 0.0 : s / static_cast<double>(list_size_.size());
}

int EventDriven::cell_of_point(const double A[3]) const {
    int c[3];
    for (int a = 0; a < 3; ++a)
        c[a] = std::clamp(static_cast<int>(std::floor(A[a] / w_[a])), 0, nc_[a] - 1);
    return (c[2] * nc_[1] + c[1]) * nc_[0] + c[0];
}

void EventDriven::cell_insert(int i, int c) {
    if (cell_count_[c] == cell_cap_) grow_cells();
    const int k = cell_count_[c]++;
    const std::size_t slot = static_cast<std::size_t>(c) * cell_cap_ + k;
    cell_bound_[slot] = bound_[i];
    cell_id_[slot] = i;
    cell_of_[i] = c;
    slot_of_[i] = k;
}

void EventDriven::cell_remove(int i) {
    // The cell's last entry fills the hole.
    const int c = cell_of_[i];
    const std::size_t base = static_cast<std::size_t>(c) * cell_cap_;
    const std::size_t slot = base + slot_of_[i];
    const std::size_t last = base + --cell_count_[c];
    cell_bound_[slot] = cell_bound_[last];
    cell_id_[slot] = cell_id_[last];
    slot_of_[cell_id_[slot]] = slot_of_[i];
}

void EventDriven::grow_cells() {
    const int cap = 2 * cell_cap_;
    const std::size_t n_cells = cell_count_.size();
    std::vector<Bound> bound(n_cells * cap);
    std::vector<int> id(n_cells * cap);
    for (std::size_t c = 0; c < n_cells; ++c)
        for (int k = 0; k < cell_count_[c]; ++k) {
            bound[c * cap + k] = cell_bound_[c * cell_cap_ + k];
            id[c * cap + k] = cell_id_[c * cell_cap_ + k];
        }
    cell_bound_.swap(bound);
    cell_id_.swap(id);
    cell_cap_ = cap;
}

void EventDriven::grow_lists() {
    const std::size_t old_stride = stride();
    capacity_ *= 2;
    std::vector<Neighbour> list(sphere_.size() * stride(), Neighbour{0, 0});
    for (std::size_t i = 0; i < sphere_.size(); ++i)
        std::copy_n(&list_[i * old_stride], list_size_[i], &list[i * stride()]);
    list_.swap(list);
}

void EventDriven::full_rebuild(double min_grid_width) {
    const int n = static_cast<int>(sphere_.size());
    grid_width_ = min_grid_width;
    for (int a = 0; a < 3; ++a) {
        nc_[a] = static_cast<int>(std::floor(L_[a] / min_grid_width));
        if (nc_[a] < 2)
            throw std::invalid_argument(
                "EventDriven: the cell (L = " + std::to_string(L_[a]) +
                ") must hold at least two grid cells as wide as the largest bounding diameter (" +
                std::to_string(min_grid_width) + ")");
        w_[a] = L_[a] / nc_[a];
    }
    const std::size_t n_cells = static_cast<std::size_t>(nc_[0]) * nc_[1] * nc_[2];
    // Renumber the spheres in grid order, so that neighbours lie close in memory and a pair
    // test mostly hits cache lines already loaded; id_ keeps the packing's numbering.
    std::vector<int> cell(n), start(n_cells + 1, 0), order(n);
    for (int i = 0; i < n; ++i) {
        Sphere& s = sphere_[i];
        for (int a = 0; a < 3; ++a) {
            s.x[a] += s.v[a] * (now_ - s.t);
            s.x[a] -= L_[a] * std::floor(s.x[a] / L_[a]);
        }
        s.t = now_;
        cell[i] = cell_of_point(s.x);
        ++start[cell[i] + 1];
    }
    for (std::size_t c = 0; c < n_cells; ++c)
        start[c + 1] += start[c];
    for (int i = 0; i < n; ++i)
        order[start[cell[i]]++] = i;
    {
        std::vector<Sphere> sphere(n);
        std::vector<double> mass(n);
        std::vector<std::uint32_t> count(n);
        std::vector<int> id(n);
        for (int k = 0; k < n; ++k) {
            sphere[k] = sphere_[order[k]];
            mass[k] = mass_[order[k]];
            count[k] = count_[order[k]];
            id[k] = id_[order[k]];
        }
        sphere_.swap(sphere);
        mass_.swap(mass);
        count_.swap(count);
        id_.swap(id);
    }
    int most = 0;
    for (std::size_t c = 0; c < n_cells; ++c) // start[c] now marks the end of cell c
        most = std::max(most, start[c] - (c > 0 ? start[c - 1] : 0));
    cell_cap_ = std::max(4, most + 2);
    cell_count_.assign(n_cells, 0);
    cell_bound_.assign(n_cells * cell_cap_, Bound{});
    cell_id_.assign(n_cells * cell_cap_, -1);
    cell_of_.assign(n, 0);
    slot_of_.assign(n, 0);
    const double g = contact_scale(now_);
    for (int i = 0; i < n; ++i) { // in memory order, so that each cell's entries are too
        const Sphere& s = sphere_[i];
        Bound& b = bound_[i];
        for (int a = 0; a < 3; ++a)
            b.A[a] = s.x[a];
        b.RB = (1.0 + skin_) * s.R0 * g;
        cell_insert(i, cell_of_point(b.A));
    }
    list_.assign(static_cast<std::size_t>(n) * stride(), Neighbour{0, 0});
    list_size_.assign(n, 0);
    rebuild_pending_ = false;
    for (int i = 0; i < n; ++i)
        build_list(i);
    ++stats_.full_rebuilds;
    predict_all();
}

void EventDriven::build_list(int i) {
    const Bound bi = bound_[i];
    int size = 0;
    int ci[3];
    {
        int c = cell_of_[i];
        ci[0] = c % nc_[0];
        c /= nc_[0];
        ci[1] = c % nc_[1];
        ci[2] = c / nc_[1];
    }
    Neighbour* li = list_of(i);
    // Neighbour cells; o* = -1, 0, +1: which lattice image of the cell's spheres lies near i.
    for (int dz = -1; dz <= 1; ++dz) {
        int cz = ci[2] + dz, oz = 0;
        if (cz < 0) {
            cz += nc_[2];
            oz = -1;
        } else if (cz >= nc_[2]) {
            cz -= nc_[2];
            oz = 1;
        }
        for (int dy = -1; dy <= 1; ++dy) {
            int cy = ci[1] + dy, oy = 0;
            if (cy < 0) {
                cy += nc_[1];
                oy = -1;
            } else if (cy >= nc_[1]) {
                cy -= nc_[1];
                oy = 1;
            }
            for (int dx = -1; dx <= 1; ++dx) {
                int cx = ci[0] + dx, ox = 0;
                if (cx < 0) {
                    cx += nc_[0];
                    ox = -1;
                } else if (cx >= nc_[0]) {
                    cx -= nc_[0];
                    ox = 1;
                }
                const int image = (ox + 1) + 3 * (oy + 1) + 9 * (oz + 1);
                const double* im = image_[image];
                const int c = (cz * nc_[1] + cy) * nc_[0] + cx;
                const std::size_t base = static_cast<std::size_t>(c) * cell_cap_;
                const int m = cell_count_[c];
                if (size + m > capacity_) { // might overflow: make room first
                    list_size_[i] = size;
                    while (size + m > capacity_)
                        grow_lists();
                    li = list_of(i);
                }
                for (int k = 0; k < m; ++k) {
                    const Bound& bj = cell_bound_[base + k];
                    const int j = cell_id_[base + k];
                    const double d0 = bj.A[0] + im[0] - bi.A[0];
                    const double d1 = bj.A[1] + im[1] - bi.A[1];
                    const double d2 = bj.A[2] + im[2] - bi.A[2];
                    const double rc = bi.RB + bj.RB;
                    // Written without a branch on the outcome (a coin toss for the predictor):
                    // the entry goes into the next slot and counts only if it is a neighbour.
                    const int hit = (d0 * d0 + d1 * d1 + d2 * d2 < rc * rc) & (j != i);
                    li[size] = Neighbour{j, image};
                    size += hit;
                }
            }
        }
    }
    list_size_[i] = size;
}

void EventDriven::relink(int i, int n_old) {
    // i's list has been rebuilt; old_list_[0, n_old) is what it was. The other lists change
    // only where the two differ: a sphere moves by at most its skin between updates, so most
    // neighbours stay (with the same image) and their lists are left alone.
    const int n_new = list_size_[i];
    for (int k = 0; k < n_old; ++k)
        mark_[old_list_[k].j] = 1 + old_list_[k].image;
    for (int k = 0; k < n_new; ++k) {
        const Neighbour e = list_of(i)[k];
        const int m = mark_[e.j];
        mark_[e.j] = 0;
        if (m == 1 + e.image) continue; // unchanged
        Neighbour* lj = list_of(e.j);
        if (m != 0) { // still a neighbour, through another image (i was wrapped)
            for (int q = 0; q < list_size_[e.j]; ++q)
                if (lj[q].j == i) lj[q].image = 26 - e.image;
            continue;
        }
        if (list_size_[e.j] >= capacity_) {
            grow_lists();
            lj = list_of(e.j);
        }
        lj[list_size_[e.j]++] = Neighbour{i, 26 - e.image};
    }
    for (int k = 0; k < n_old; ++k) {
        const int j = old_list_[k].j;
        if (mark_[j] == 0) continue;
        mark_[j] = 0; // no longer a neighbour: remove i from j's list
        Neighbour* lj = list_of(j);
        const int nj = list_size_[j];
        int kept = 0;
        for (int q = 0; q < nj; ++q) { // branch-free compaction
            lj[kept] = lj[q];
            kept += lj[q].j != i;
        }
        list_size_[j] = kept;
    }
}

void EventDriven::predict(int i, double& t_best, Event& best) const {
    const Sphere& si = sphere_[i];
    const Bound& bi = bound_[i];
    const double dti = now_ - si.t;
    const double xi[3] = {si.x[0] + si.v[0] * dti, si.x[1] + si.v[1] * dti,
                          si.x[2] + si.v[2] * dti};
    const double g = contact_scale(now_);
    double tau_best = kInf;
    best = Event{kNone, 0};
    {
        // Exit from the bounding sphere: |x_i - A_i + v tau| = RB - R_i(now) - dR_i/dt tau, the
        // first root of A tau^2 + 2 B tau + C = 0 with C < 0 while inside.
        const double dr[3] = {xi[0] - bi.A[0], xi[1] - bi.A[1], xi[2] - bi.A[2]};
        const double s = bi.RB - si.R0 * g;
        const double u = -si.R0 * beta_;
        const double c = dr[0] * dr[0] + dr[1] * dr[1] + dr[2] * dr[2] - s * s;
        const double b = dr[0] * si.v[0] + dr[1] * si.v[1] + dr[2] * si.v[2] - s * u;
        const double a = si.v[0] * si.v[0] + si.v[1] * si.v[1] + si.v[2] * si.v[2] - u * u;
        if (c >= 0.0 || s <= 0.0) {
            tau_best = 0.0;
        } else if (b > 0.0 || a > 0.0) {
            const double sq = std::sqrt(std::max(0.0, b * b - a * c));
            tau_best = b > 0.0 ? -c / (b + sq) : (sq - b) / a;
        }
        best.partner = tau_best < kInf ? kUpdate : kNone;
    }
    const Neighbour* li = list_of(i);
    const int ni = list_size_[i];
    // The hot loop. collision_time's tests are folded into one branch that is rarely taken:
    // receding pairs, misses and pairs that cannot beat tau_best (tau >= C / 2|B| when A >= 0)
    // all fall through. Whether a given pair approaches is a coin toss for the branch
    // predictor; this branch-poor form is 1.4 times faster than plain collision_time calls.
    if (beta_ == 0.0) {
        // Fixed radii (every fixed-volume run): the same with u = 0 spelt out, 4 % faster.
        int k = 0;
#ifdef GRANPACK_EDMD_AVX2
        if (kHasAvx2) {
            static_assert(sizeof(Sphere) == 8 * sizeof(double) && sizeof(Neighbour) == 8);
            int j_best = -1;
            k = pair_test_avx2(sphere_[0].x, i, &li[0].j, ni, image_, now_, xi, si.v, si.R0,
                               tau_best, j_best);
            if (j_best >= 0) best = Event{j_best, count_[j_best]};
        }
#endif
        for (; k < ni; ++k) {
            const int j = li[k].j;
            const double* im = image_[li[k].image];
            const Sphere& sj = sphere_[j];
            const double dtj = now_ - sj.t;
            const double dv0 = sj.v[0] - si.v[0], dv1 = sj.v[1] - si.v[1], dv2 = sj.v[2] - si.v[2];
            const double dr0 = sj.x[0] + sj.v[0] * dtj + im[0] - xi[0];
            const double dr1 = sj.x[1] + sj.v[1] * dtj + im[1] - xi[1];
            const double dr2 = sj.x[2] + sj.v[2] * dtj + im[2] - xi[2];
            const double s = si.R0 + sj.R0;
            const double b = dr0 * dv0 + dr1 * dv1 + dr2 * dv2;
            const double a = dv0 * dv0 + dv1 * dv1 + dv2 * dv2;
            const double c = dr0 * dr0 + dr1 * dr1 + dr2 * dr2 - s * s;
            const double d = b * b - a * c;
            const bool candidate = (b < 0.0) & (c < -2.0 * b * tau_best) & (d >= 0.0);
            if (candidate) {
                const double tau = c <= 0.0 ? 0.0 : c / (std::sqrt(d) - b);
                if (tau < tau_best) {
                    tau_best = tau;
                    best.partner = j;
                    best.count = count_[j];
                }
            }
        }
    } else {
        for (int k = 0; k < ni; ++k) {
            const int j = li[k].j;
            const double* im = image_[li[k].image];
            const Sphere& sj = sphere_[j];
            const double dtj = now_ - sj.t;
            const double dv[3] = {sj.v[0] - si.v[0], sj.v[1] - si.v[1], sj.v[2] - si.v[2]};
            const double dr[3] = {sj.x[0] + sj.v[0] * dtj + im[0] - xi[0],
                                  sj.x[1] + sj.v[1] * dtj + im[1] - xi[1],
                                  sj.x[2] + sj.v[2] * dtj + im[2] - xi[2]};
            const double s0 = si.R0 + sj.R0;
            const double s = s0 * g, u = s0 * beta_;
            const double b = dr[0] * dv[0] + dr[1] * dv[1] + dr[2] * dv[2] - s * u;
            const double a = dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2] - u * u;
            const double c = dr[0] * dr[0] + dr[1] * dr[1] + dr[2] * dr[2] - s * s;
            const double d = b * b - a * c;
            // A < 0 (spheres slower than their growth) always needs the full solution.
            const bool candidate = ((b < 0.0) & (c < -2.0 * b * tau_best) & (d >= 0.0)) | (a < 0.0);
            if (candidate) {
                const double tau = collision_time(dr, dv, s, u, tau_best);
                if (tau < tau_best) {
                    tau_best = tau;
                    best.partner = j;
                    best.count = count_[j];
                }
            }
        }
    }
    t_best = now_ + tau_best;
}

void EventDriven::predict_all() {
    const int n = static_cast<int>(sphere_.size());
    for (int i = 0; i < n; ++i)
        predict(i, tree_[leaves_ + i].t, event_[i]);
    tree_build();
}

void EventDriven::tree_build() {
    for (int k = leaves_ - 1; k >= 1; --k) {
        const Node& l = tree_[2 * k];
        const Node& r = tree_[2 * k + 1];
        tree_[k] = r.t < l.t ? r : l;
    }
}

void EventDriven::tree_set(int i, double t) {
    int k = leaves_ + i;
    tree_[k].t = t;
    while (k > 1) {
        const Node& l = tree_[k & ~1];
        const Node& r = tree_[k | 1];
        const Node w = r.t < l.t ? r : l; // which child wins is unpredictable: a select
        k >>= 1;
        // Nothing above changes once a node keeps its event.
        if (w.i == tree_[k].i && w.t == tree_[k].t) break;
        tree_[k] = w;
    }
}

void EventDriven::schedule(int i) {
    double t;
    predict(i, t, event_[i]);
    tree_set(i, t);
}

void EventDriven::process_collision(int i, int j, double t) {
    Sphere& a = sphere_[i];
    Sphere& b = sphere_[j];
    double dr[3], n[3];
    double r2 = 0.0;
    for (int k = 0; k < 3; ++k) {
        a.x[k] += a.v[k] * (t - a.t);
        b.x[k] += b.v[k] * (t - b.t);
        double d = b.x[k] - a.x[k];
        d -= L_[k] * std::nearbyint(d / L_[k]);
        dr[k] = d;
        r2 += d * d;
    }
    a.t = t;
    b.t = t;
    const double r = std::sqrt(r2);
    const double s0 = a.R0 + b.R0;
    // Growth speed of the contact distance, referred to the actual centre distance r so that
    // the rule reverses B = dr.dv - s u exactly (r = s up to round-off).
    const double u_c = s0 * beta_ * (s0 * contact_scale(t)) / r;
    double vn = 0.0;
    for (int k = 0; k < 3; ++k) {
        n[k] = dr[k] / r;
        vn += (b.v[k] - a.v[k]) * n[k];
    }
    const double mi = mass_[i], mj = mass_[j];
    const double J = collision_impulse(vn, u_c, mi, mj);
    double vn_out = 0.0;
    for (int k = 0; k < 3; ++k) {
        a.v[k] -= J / mi * n[k];
        b.v[k] += J / mj * n[k];
        vn_out += (b.v[k] - a.v[k]) * n[k];
    }
    stats_.min_separation_speed = std::min(stats_.min_separation_speed, vn_out - u_c);
    stats_.ke_time += ke_ * (t - t_ke_);
    t_ke_ = t;
    ke_ += 0.5 * J * (vn + vn_out);
    stats_.virial += J * r;
    ++stats_.collisions;
    ++count_[i];
    ++count_[j];
    schedule(i);
    schedule(j);
}

void EventDriven::process_update(int i, double t) {
    Sphere& s = sphere_[i];
    Bound& b = bound_[i];
    for (int k = 0; k < 3; ++k) {
        s.x[k] += s.v[k] * (t - s.t);
        // Wrapping only here keeps every stored image valid: a sphere never strays further
        // than its skin from the centre of its bounding sphere, which lies in the cell.
        s.x[k] -= L_[k] * std::floor(s.x[k] / L_[k]);
        b.A[k] = s.x[k];
    }
    s.t = t;
    b.RB = (1.0 + skin_) * s.R0 * contact_scale(t);
    cell_remove(i);
    cell_insert(i, cell_of_point(b.A));
    if (2.0 * b.RB > grid_width_) rebuild_pending_ = true; // growth outran the grid
    if (!rebuild_pending_) {
        const int n_old = list_size_[i];
        old_list_.assign(list_of(i), list_of(i) + n_old);
        build_list(i);
        relink(i, n_old);
    }
    ++stats_.neighbour_updates;
    schedule(i);
}

std::uint64_t EventDriven::advance(double duration, std::uint64_t max_collisions) {
    const std::uint64_t n = sphere_.size();
    if (n == 0 || max_collisions == 0) return 0;
    const std::uint64_t reset_every = 64 * n;
    double t_limit = now_ + duration;
    std::uint64_t done = 0;
    while (done < max_collisions) {
        const Node top = tree_[1];
        if (!(top.t <= t_limit) || top.t == kInf) { // the limit, or nothing will ever happen
            if (std::isfinite(t_limit)) now_ = t_limit;
            break;
        }
        now_ = top.t;
        const Event e = event_[top.i];
        if (e.partner >= 0) {
            if (count_[e.partner] != e.count) {
                ++stats_.stale_events;
                schedule(top.i);
            } else {
                process_collision(top.i, e.partner, now_);
                ++done;
            }
        } else {
            process_update(top.i, now_);
        }
        if (rebuild_pending_ || ++events_since_reset_ >= reset_every) {
            // Clock reset; the lists are rebuilt too, which re-sorts the spheres in memory.
            t_limit -= now_;
            synchronise();
            double Rmax = 0.0;
            for (const auto& sp : sphere_)
                Rmax = std::max(Rmax, sp.R0);
            const double factor = rebuild_pending_ ? 2.2 : 2.0;
            full_rebuild(std::max(grid_width_, factor * (1.0 + skin_) * Rmax));
        }
    }
    stats_.ke_time += ke_ * (now_ - t_ke_);
    t_ke_ = now_;
    return done;
}

void EventDriven::synchronise() {
    for (auto& s : sphere_) {
        const double dt = now_ - s.t;
        for (int k = 0; k < 3; ++k)
            s.x[k] += s.v[k] * dt;
        s.t = 0.0;
    }
    for (std::size_t i = 0; i < sphere_.size(); ++i)
        tree_[leaves_ + i].t -= now_;
    tree_build();
    const double g = contact_scale(now_);
    for (auto& s : sphere_)
        s.R0 *= g;
    beta_ /= g; // keeps d sigma/dt, and with it every predicted event, unchanged
    origin_ += now_;
    t_ke_ -= now_;
    now_ = 0.0;
    ke_ = kinetic_energy();
    events_since_reset_ = 0;
    ++stats_.clock_resets;
}

void EventDriven::set_growth_rate(double dsigma_dt) {
    synchronise();
    growth_rate_ = dsigma_dt;
    beta_ = dsigma_dt / mean_diameter();
    predict_all();
}

void EventDriven::scale_velocities(double f) {
    synchronise();
    for (auto& s : sphere_)
        for (double& vk : s.v)
            vk *= f;
    ke_ = kinetic_energy();
    predict_all();
}

void EventDriven::write_to(Packing& p) {
    synchronise();
    const std::size_t n = sphere_.size();
    p.r.resize(n);
    p.v.resize(n);
    p.R.resize(n);
    if (p.omega.size() != n) p.omega.assign(n, Vec3::Zero());
    for (std::size_t i = 0; i < n; ++i) {
        const Sphere& s = sphere_[i];
        p.r[id_[i]] = p.cell.wrap(Vec3(s.x[0], s.x[1], s.x[2]));
        p.v[id_[i]] = Vec3(s.v[0], s.v[1], s.v[2]);
        p.R[id_[i]] = s.R0;
    }
    p.time += time() - written_time_;
    written_time_ = time();
}

} // namespace granpack::edmd
