#include "md/engine.hpp"

#include "md/equilibrium.hpp"

#include "md/integrate.hpp"
#include "md/touching.hpp"

#include <omp.h>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>

namespace granpack::md {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "the vector pass reads positions as doubles");

namespace {
/// Contacts per chunk of the contact pass: the chunk's columns (33 doubles a contact) stay in
/// the first-level caches between the gather, the kernel and the write-back, where one batch
/// of all ~8000 contacts (2 MB) would stream through memory three times.
#ifndef GRANPACK_CHUNK
#define GRANPACK_CHUNK 32
#endif
constexpr int kChunk = GRANPACK_CHUNK;
} // namespace

double time_step(const Packing& p, double factor) {
    if (p.size() == 0) throw std::invalid_argument("time_step: empty packing");
    double mmin = p.mass(0), rmax = p.R[0];
    for (std::size_t i = 0; i < p.size(); ++i) {
        mmin = std::min(mmin, p.mass(i));
        rmax = std::max(rmax, p.R[i]);
    }
    const contact::Law law = contact::Law::from(p.material);
    const double Rstar = 0.5 * rmax;
    const double kn = law.normal_stiffness(law.deflection_for(1.0, Rstar), Rstar);
    return factor * std::sqrt(mmin / kn);
}

Engine::Engine(Packing& p, const Options& o, Modes modes)
    : p_(p), opt_(o), modes_(std::move(modes)) {
    const std::size_t n = p.size();
    if (p.v.size() != n || p.omega.size() != n || p.R.size() != n)
        throw std::invalid_argument("Engine: packing arrays have inconsistent sizes");
    if ((!modes_.frozen.empty() && modes_.frozen.size() != n) ||
        (!modes_.external_force.empty() && modes_.external_force.size() != n))
        throw std::invalid_argument("Engine: frozen and external_force need one entry per sphere");
    law_ = contact::Law::from(p.material);
    isa_ = contact::kernel_isa();
    dt_ = o.dt > 0.0 ? o.dt : time_step(p, o.dt_factor);
    double mass = 0.0;
    for (std::size_t i = 0; i < n; ++i)
        mass += p.mass(i);
    cell_mass_ = o.cell_mass > 0.0 ? o.cell_mass : o.cell_mass_factor * mass;
    for (auto& a : axes_)
        a = o.stress_control ? AxisControl{AxisControl::Kind::stress, p.pressure_target}
                             : AxisControl{};
    cell_moves_ = o.stress_control;
    mono_ = n > 0 && std::all_of(p.R.begin(), p.R.end(), [&](double x) { return x == p.R[0]; });
    if (mono_) {
        mono_meff_ = 0.5 * p.mass(0);
        mono_sqrt_Rstar_ = std::sqrt(0.5 * p.R[0]);
    }
    force_.assign(n, Vec3::Zero());
    torque_.assign(n, Vec3::Zero());
    dt_over_m_.resize(n);
    dt_over_I_.resize(n);
    mass_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        mass_[i] = p.mass(i);
        dt_over_m_[i] = dt_ / p.mass(i);
        dt_over_I_[i] = dt_ / p.inertia(i);
    }
    touching_.resize(std::max(1, o.threads));
    if (o.threads > 1) {
        touching_b_.resize(o.threads);
        touching_imp_.resize(o.threads);
    }
    virial_blocks_.assign((n + kVirialBlock - 1) / kVirialBlock, Eigen::Matrix3d::Zero());
    list_.build(p.cell, p.r, p.R, o.skin);
    list_.seed_history(p.contacts);
    active_.resize(list_.pairs());
    for (std::size_t k = 0; k < list_.pairs(); ++k)
        active_[k] = list_.hist[k].h != 0.0 ? kLive : 0;
    after_build();
}

Engine::~Engine() = default;

std::unique_ptr<Dynamics> make_dynamics(Packing& p, const Options& o, Modes modes) {
    return std::make_unique<Engine>(p, o, std::move(modes));
}

void Engine::set_axis(int a, const AxisControl& c) {
    if (a < 0 || a > 2) throw std::invalid_argument("Engine::set_axis: axis must be 0, 1 or 2");
    if (!std::isfinite(c.value))
        throw std::invalid_argument("Engine::set_axis: the target must be finite");
    axes_[static_cast<std::size_t>(a)] = c;
    if (c.kind == AxisControl::Kind::strain_rate) p_.cell.Ldot[a] = c.value * p_.cell.L[a];
    if (c.kind == AxisControl::Kind::fixed) p_.cell.Ldot[a] = 0.0;
    cell_moves_ = std::any_of(axes_.begin(), axes_.end(), [](const AxisControl& x) {
        return x.kind != AxisControl::Kind::fixed;
    });
}

double Engine::kinetic_energy() const {
    return kinetic_energy_per_particle(p_);
}

void Engine::freeze(std::size_t i) {
    make_lazy_histories(); // a pair of two frozen spheres keeps its history as it is now
    if (modes_.frozen.empty()) modes_.frozen.assign(p_.size(), 0);
    modes_.frozen.at(i) = 1;
}

void Engine::Touching::reserve(int pairs) {
    for (auto* col : {&k, &i, &opened})
        col->resize(pairs + 8);
    for (auto* col : {&dx, &dy, &dz})
        col->resize(pairs + 8);
    lanes.reserve(kChunk);
}

Engine::PairSet Engine::list_pairs() {
    return {list_.nbr.data(), pair_row_.data(), active_.data(), list_.hist.data()};
}

void Engine::after_build() {
    // Every sphere is where the list was built: no displacement since (rebuild_due).
    for (PerThread& pt : per_thread_)
        pt.disp_bound = 0.0;
    const std::size_t np = list_.pairs();
    pair_row_.resize(np);
    for (std::size_t i = 0; i + 1 < list_.start.size(); ++i)
        std::fill(pair_row_.begin() + list_.start[i], pair_row_.begin() + list_.start[i + 1],
                  static_cast<int>(i));
    partition();
    if (opt_.threads == 1) {
        touching_[0].reserve(static_cast<int>(np));
        return;
    }
    assign_imports();
    for (std::size_t t = 0; t < touching_.size(); ++t) {
        const int* start = list_.start.data();
        touching_[t].reserve(start[split_[t]] - start[bounds_[t]]);
        touching_b_[t].reserve(start[bounds_[t + 1]] - start[split_[t]]);
        touching_imp_[t].reserve(static_cast<int>(imports_[t].nbr.size()));
    }
}

void Engine::partition() {
    // Equal work per thread, with the boundaries on whole virial blocks so that the virial's
    // summation order does not depend on them. The work of a listed pair is its touching test,
    // and the contact law if it touched at the last evaluation (active_): in relative units of
    // the dense benchmark's phase timers (docs/PERFORMANCE.md, session 15), 1 and 9 for a row's
    // own pair, 1.5 and 9.5 for an imported one (its i is farther in memory; 1 and 8-9 when the
    // two cores are close, 1.8 and 11 when far). Which pairs a thread imports depends on the
    // boundaries: they are set once without imports, then again with each pair that crosses one
    // of those boundaries counted at its j as well.
    const int nt = std::max(1, opt_.threads);
    const int n = static_cast<int>(p_.size());
    bounds_.assign(nt + 1, n);
    bounds_[0] = 0;
    if (nt == 1) return;
    std::vector<double> own(n, 0.0), cost(n + 1, 0.0); // cost[i]: the work of spheres [0, i)
    for (int i = 0; i < n; ++i)
        for (int k = list_.start[i]; k < list_.start[i + 1]; ++k)
            own[i] += active_[k] != 0 ? 10.0 : 1.0;
    auto place = [&](const std::vector<double>& extra) {
        for (int i = 0; i < n; ++i)
            cost[i + 1] = cost[i] + own[i] + extra[i];
        bounds_.assign(nt + 1, n);
        bounds_[0] = 0;
        int t = 1;
        for (int i = 0; i < n && t < nt; i += kVirialBlock)
            if (cost[i] >= cost[n] * t / nt) bounds_[t++] = i;
    };
    std::vector<double> extra(n, 0.0);
    place(extra);
    const std::vector<int> owner = owners();
    for (std::size_t k = 0; k < list_.pairs(); ++k)
        if (owner[pair_row_[k]] != owner[list_.nbr[k]])
            extra[list_.nbr[k]] += active_[k] != 0 ? 11.0 : 1.5;
    place(extra);
}

std::vector<int> Engine::owners() const {
    std::vector<int> owner(p_.size());
    for (std::size_t t = 0; t + 1 < bounds_.size(); ++t)
        std::fill(owner.begin() + bounds_[t], owner.begin() + bounds_[t + 1], static_cast<int>(t));
    return owner;
}

void Engine::assign_imports() {
    const int n = static_cast<int>(p_.size());
    const int nt = std::max(1, opt_.threads);
    const std::vector<int> owner = owners();
    imports_.assign(nt, {});
    shared_runs_.assign(nt, {});
    split_.assign(nt, 0);
    std::vector<char> read_by_other(n, 0); // some other thread reads the sphere
    for (int t = 0; t < nt; ++t) {
        // Its imported pairs: rows of lower threads, j its own, in list order.
        Imports& im = imports_[t];
        for (int k = 0; k < list_.start[bounds_[t]]; ++k)
            if (owner[list_.nbr[k]] == t) {
                im.nbr.push_back(list_.nbr[k]);
                im.row.push_back(pair_row_[k]);
                im.active.push_back(active_[k]);
                im.hist.push_back(list_.hist[k]);
            }
        // The spheres it reads of other threads: its rows' j of higher threads, its imported
        // pairs' i.
        for (int k = list_.start[bounds_[t]]; k < list_.start[bounds_[t + 1]]; ++k)
            if (owner[list_.nbr[k]] != t) read_by_other[list_.nbr[k]] = 1;
        for (const int i : im.row)
            read_by_other[i] = 1;
        // The split of its rows: the middle block boundary (touching_b_ is found first).
        const int a = bounds_[t], b = bounds_[t + 1];
        split_[t] = std::min(b, a + (b - a) / 2 / kVirialBlock * kVirialBlock);
    }
    for (int t = 0; t < nt; ++t)
        for (int s = bounds_[t]; s < bounds_[t + 1]; ++s) {
            if (read_by_other[s] == 0) continue;
            int e = s + 1;
            while (e < bounds_[t + 1] && read_by_other[e] != 0)
                ++e;
            shared_runs_[t].push_back({s, e});
            s = e;
        }
}

namespace {
/// The branch vector of the nearest image, as pass 1 computes it (touching.hpp: the vector
/// pass gives the same bits).
inline Vec3 nearest_image(Vec3 d, const Vec3& L, const Vec3& half) {
    for (int a = 0; a < 3; ++a) { // rare and well predicted: pairs across the boundary
        if (d[a] > half[a])
            d[a] -= L[a];
        else if (d[a] < -half[a])
            d[a] += L[a];
    }
    return d;
}
} // namespace

void Engine::make_lazy_histories() {
    // The frictionless pass writes no history (kLazy): T is zero and n, h, sqrt h are those of
    // the geometry of the last evaluation, i.e. of the positions now (nothing moved since), by
    // the same operations as the kernel (contact::geometry: the same bits).
    const Vec3 L = p_.cell.L, half = 0.5 * L;
    for (std::size_t k = 0; k < active_.size(); ++k) {
        if (active_[k] != kLazy) continue;
        const int i = pair_row_[k], j = list_.nbr[k];
        const Vec3 d = nearest_image(p_.r[j] - p_.r[i], L, half);
        // (m_eff and sqrt R* enter only K_N and the viscosity, not read here.)
        const contact::Geometry g = contact::geometry(law_, d, p_.R[i] + p_.R[j], 1.0, 1.0);
        contact::History& hk = list_.hist[k];
        hk.T = Vec3::Zero();
        hk.n = g.n;
        hk.h = g.h;
        hk.sqrt_h = g.sqrt_h;
        active_[k] = kLive;
    }
}

void Engine::find_touching(const PairSet& ps, int k0, int k1, Touching& buf) {
    const Vec3 L = p_.cell.L, half = 0.5 * L;
    const Vec3* r = p_.r.data();
    const double* R = p_.R.data();
    const int* nbr = ps.nbr;
    const int* row = ps.row;
    int* bk = buf.k.data();
    int* bi = buf.i.data();
    double *bx = buf.dx.data(), *by = buf.dy.data(), *bz = buf.dz.data();
    unsigned char* active = ps.active;
    // Pairs of two frozen spheres move nothing: they are not evaluated, and their histories
    // are kept as they were (their geometry cannot change).
    const char* fz = modes_.frozen.empty() ? nullptr : modes_.frozen.data();
    const bool allow_new = !modes_.no_new_contacts;
#if defined(__x86_64__)
    if (isa_ == contact::Isa::avx512 && fz == nullptr) {
        // 8 pairs per instruction, the same touching set and branch vectors (touching.hpp).
        touching_detail::Input in{reinterpret_cast<const double*>(p_.r.data()),
                                  static_cast<int>(p_.size()),
                                  R,
                                  mono_ ? R[0] + R[0] : 0.0,
                                  nbr,
                                  row,
                                  active,
                                  {L[0], L[1], L[2]},
                                  {half[0], half[1], half[2]},
                                  allow_new};
        int n_opened = 0;
        buf.count = touching_detail::run_avx512(in, k0, k1, bk, bi, bx, by, bz, buf.opened.data(),
                                                &n_opened);
        for (int u = 0; u < n_opened; ++u) { // rare: contacts that opened
            const int k = buf.opened[u];
            ps.hist[k] = contact::History{};
            active[k] = 0;
        }
        return;
    }
#endif
    int m = 0;
    for (int k = k0; k < k1; ++k) {
        const int i = row[k], j = nbr[k];
        const Vec3 d = nearest_image(r[j] - r[i], L, half);
        const double c = R[i] + R[j];
        const bool touching = (d.squaredNorm() < c * c) & (allow_new | (active[k] != 0));
        // Branch-free compaction: always write, advance only when touching.
        bk[m] = k;
        bi[m] = i;
        bx[m] = d[0];
        by[m] = d[1];
        bz[m] = d[2];
        const bool both_frozen = fz && fz[i] && fz[j];
        m += touching & !both_frozen;
        if (!touching & (active[k] != 0)) { // a contact opened: rare
            ps.hist[k] = contact::History{};
            active[k] = 0;
        }
    }
    buf.count = m;
}

template <bool Imported, bool Friction>
void Engine::contact_pass(const PairSet& ps, Touching& buf, int j_end) {
    // Friction false (mu = 0): the law reads neither the spins nor the old T, n, h, sqrt h
    // (their columns keep the zeros or stale values they hold, unread), T is zero, and each
    // torque half is n x 0 times a lever arm, a signed zero that leaves a sum started from +0
    // at +0: the torques are not gathered or added, with the same bits.
    using contact::Col;
    const Vec3 rate = p_.cell.strain_rate();
    const Vec3* v = p_.v.data();
    const Vec3* w = p_.omega.data();
    const double* R = p_.R.data();
    const int* nbr = ps.nbr;
    contact::History* hist = ps.hist;
    unsigned char* active = ps.active;
    contact::Lanes& ln = buf.lanes;
    const std::size_t s1 = ln.stride(), s2 = 2 * s1;
    double *dx = ln.col(Col::dx), *vx = ln.col(Col::vx), *wix = ln.col(Col::wix);
    double *wjx = ln.col(Col::wjx), *Ri = ln.col(Col::Ri), *Rj = ln.col(Col::Rj);
    double *meff = ln.col(Col::meff), *sqrt_Rstar = ln.col(Col::sqrt_Rstar);
    double *Tx = ln.col(Col::Tx), *nx = ln.col(Col::nx), *hh = ln.col(Col::h);
    double* sqrt_h = ln.col(Col::sqrt_h);
    const double *Fx = ln.col(Col::Fx), *Qix = ln.col(Col::Qix), *Qjx = ln.col(Col::Qjx);
    const int count = buf.count;
    Eigen::Matrix3d W = Eigen::Matrix3d::Zero();
    int block = count > 0 ? buf.i[0] / kVirialBlock : 0;
    for (int c0 = 0; c0 < count; c0 += kChunk) {
        const int nc = std::min(kChunk, count - c0);
        const int* ck = buf.k.data() + c0;
        const int* ci = buf.i.data() + c0;
        const double* cdx = buf.dx.data() + c0;
        const double* cdy = buf.dy.data() + c0;
        const double* cdz = buf.dz.data() + c0;
        // Gather the pair data into columns; relative velocity as in the scalar law's caller:
        // v_j - v_i + rate (.) d per component.
        for (int m = 0; m < nc; ++m) {
            const int i = ci[m], k = ck[m], j = nbr[k];
            const contact::History& hk = hist[k];
            const Vec3 dm(cdx[m], cdy[m], cdz[m]);
            for (int a = 0; a < 3; ++a) {
                const std::size_t o = a * s1 + m;
                dx[o] = dm[a];
                vx[o] = (v[j][a] - v[i][a]) + rate[a] * dm[a];
                if constexpr (Friction) {
                    wix[o] = w[i][a];
                    wjx[o] = w[j][a];
                    Tx[o] = hk.T[a];
                    nx[o] = hk.n[a];
                }
            }
            Ri[m] = R[i];
            Rj[m] = R[j];
            if constexpr (Friction) {
                hh[m] = hk.h;
                sqrt_h[m] = hk.sqrt_h;
            }
            double me = mono_meff_, sr = mono_sqrt_Rstar_;
            if (!mono_) { // equal spheres (the paper's samples) skip a division and a root
                const double mi = p_.mass(i), mj = p_.mass(j);
                me = mi * mj / (mi + mj);
                sr = std::sqrt(R[i] * R[j] / (R[i] + R[j]));
            }
            meff[m] = me;
            sqrt_Rstar[m] = sr;
        }
        contact::evaluate_lanes(isa_, law_, dt_, ln, nc);
        // Write back in pair order: histories, then forces exactly as the scalar loop added
        // them (engine.hpp: the summation order per sphere is part of the results' bits).
        for (int m = 0; m < nc; ++m) {
            const int k = ck[m];
            if constexpr (Friction) {
                contact::History& hk = hist[k];
                hk.T = Vec3(Tx[m], Tx[s1 + m], Tx[s2 + m]);
                hk.n = Vec3(nx[m], nx[s1 + m], nx[s2 + m]);
                hk.h = hh[m];
                hk.sqrt_h = sqrt_h[m];
                active[k] = kLive;
            } else {
                active[k] = kLazy; // made when read (make_lazy_histories)
            }
        }
        auto load3 = [&](const double* c, int m) { return Vec3(c[m], c[s1 + m], c[s2 + m]); };
        if constexpr (Imported) { // a lower thread's rows: only the j halves are ours
            for (int m = 0; m < nc; ++m) {
                const int j = nbr[ck[m]];
                force_[j] += load3(Fx, m);
                if constexpr (Friction) torque_[j] += load3(Qjx, m);
            }
            continue; // the row's owner adds the virial
        } else {
            // One row at a time, the row sphere's sums held in registers: the pairs of row i
            // have j > i, so nothing else adds to force_[i] or torque_[i] while they are
            // added, and the sums are the same operations in the same order.
            for (int m = 0; m < nc;) {
                const int i = ci[m];
                Vec3 Fi = force_[i], Qi = torque_[i];
                for (; m < nc && ci[m] == i; ++m) {
                    const int j = nbr[ck[m]];
                    const Vec3 F = load3(Fx, m);
                    Fi -= F;
                    if constexpr (Friction) Qi += load3(Qix, m);
                    if (j < j_end) { // else a higher thread's sphere: it adds the half itself
                        force_[j] += F;
                        if constexpr (Friction) torque_[j] += load3(Qjx, m);
                    }
                }
                force_[i] = Fi;
                if constexpr (Friction) torque_[i] = Qi;
            }
        }
        // The virial, W += F d^T per pair in pair order within a block of rows, its nine sums
        // held in registers (a run of the chunk at a time that stays in one block).
        for (int m0 = 0; m0 < nc;) {
            const int b = ci[m0] / kVirialBlock;
            if (b != block) {
                virial_blocks_[block] = W;
                W.setZero();
                block = b;
            }
            int m1 = m0 + 1;
            while (m1 < nc && ci[m1] / kVirialBlock == b)
                ++m1;
            double w00 = W(0, 0), w01 = W(0, 1), w02 = W(0, 2);
            double w10 = W(1, 0), w11 = W(1, 1), w12 = W(1, 2);
            double w20 = W(2, 0), w21 = W(2, 1), w22 = W(2, 2);
            for (int m = m0; m < m1; ++m) {
                const double f0 = Fx[m], f1 = Fx[s1 + m], f2 = Fx[s2 + m];
                const double d0 = cdx[m], d1 = cdy[m], d2 = cdz[m];
                w00 += f0 * d0, w01 += f0 * d1, w02 += f0 * d2;
                w10 += f1 * d0, w11 += f1 * d1, w12 += f1 * d2;
                w20 += f2 * d0, w21 += f2 * d1, w22 += f2 * d2;
            }
            W << w00, w01, w02, w10, w11, w12, w20, w21, w22;
            m0 = m1;
        }
    }
    if (!Imported && count > 0) virial_blocks_[block] = W;
}

namespace {
/// Asks for the cache line of p for writing (PREFETCHW; a no-op on x86-64 CPUs without it).
inline void prefetch_write(const void* p) {
#if defined(__x86_64__)
    asm volatile("prefetchw %0" : : "m"(*static_cast<const char*>(p)));
#else
    (void)p;
#endif
}

} // namespace

void Engine::prefetch_shared_for_write(int t, bool positions) const {
    // Thread t's spheres that other threads read in their pair passes: their lines of r, v
    // (drift) and of v, omega (kick) are in the readers' caches too. Asked for writing all at
    // once, the lines' ownership moves in parallel instead of one store at a time.
    const Vec3* r = p_.r.data();
    const Vec3* v = p_.v.data();
    const Vec3* w = p_.omega.data();
    for (const auto& [i0, i1] : shared_runs_[t])
        for (int i = i0; i < i1 + 2; i += 2) {
            const int j = std::min(i, i1 - 1);
            if (positions) prefetch_write(r + j);
            prefetch_write(v + j);
            if (!positions) prefetch_write(w + j);
        }
}

void Engine::compute_forces() {
    // One thread; run_threads() runs the same passes inside its parallel region.
    for (auto& b : virial_blocks_)
        b.setZero();
    std::fill(force_.begin(), force_.end(), Vec3::Zero());
    std::fill(torque_.begin(), torque_.end(), Vec3::Zero());
    const int n = static_cast<int>(p_.size());
    const PairSet all = list_pairs();
    find_touching(all, 0, list_.start[n], touching_[0]);
    if (law_.mu > 0.0)
        contact_pass<false, true>(all, touching_[0], n);
    else
        contact_pass<false, false>(all, touching_[0], n);
    virial_.setZero();
    add_virial_blocks(0, static_cast<int>(virial_blocks_.size()), virial_);
}

void Engine::add_virial_blocks(int b0, int b1, Eigen::Matrix3d& W) const {
    for (int b = b0; b < b1; ++b)
        W += virial_blocks_[b];
}

Vec3 Engine::drift_cell() {
    // L += dt L'; the spheres' positions and velocities scale with the cell (drift()).
    Vec3 ratio(1.0, 1.0, 1.0);
    if (cell_moves_) {
        Cell& cell = p_.cell;
        const Vec3 Lnew = cell.L + dt_ * cell.Ldot;
        ratio = Lnew.cwiseQuotient(cell.L);
        cell.L = Lnew;
    }
    return ratio;
}

double Engine::drift(int i0, int i1, const Vec3& ratio) {
    // s += dt s'. In physical storage r = L s and v = L s'. The cell, dt and the arrays are read
    // into locals once: the stores into r and v could otherwise alias them, and the compiler would
    // read them again for every sphere (the same operations, the same bits).
    const Vec3 L = p_.cell.L;
    const double dt = dt_;
    Vec3* r = p_.r.data();
    Vec3* v = p_.v.data();
    const char* frozen = modes_.frozen.empty() ? nullptr : modes_.frozen.data();
#if defined(__x86_64__)
    if (isa_ == contact::Isa::avx512 && frozen == nullptr) // 8 spheres per instruction
        return integrate_detail::drift_avx512(reinterpret_cast<double*>(r + i0),
                                              reinterpret_cast<double*>(v + i0), i1 - i0,
                                              ratio.data(), L.data(), dt);
#endif
    double vmax2 = 0.0;
    for (int i = i0; i < i1; ++i) {
        if (frozen != nullptr && frozen[i]) {
            r[i] = ratio.cwiseProduct(r[i]);
            continue;
        }
        const Vec3 vi = v[i];
        vmax2 = std::max(vmax2, vi.squaredNorm());
        Vec3 ri = ratio.cwiseProduct(r[i] + dt * vi);
        for (int a = 0; a < 3; ++a) {
            if (ri[a] >= L[a])
                ri[a] -= L[a];
            else if (ri[a] < 0.0)
                ri[a] += L[a];
        }
        r[i] = ri;
        v[i] = ratio.cwiseProduct(vi);
    }
    return vmax2;
}

bool Engine::rebuild_due(int t, int i0, int i1, const Vec3& ratio, double vmax2) {
    // The displacement D = L (s - s0) of a sphere becomes ratio (D + dt v) in a step (drift():
    // scaled positions move by dt v / L, and the new cell measures them), so |D| grows at most
    // to max(ratio) (|D| + dt |v|). The relative and absolute margins cover the round-off of
    // the positions' scaling (~1e-15 a a step) and of this bound; a NaN goes to the exact test.
    double& bound = per_thread_[t].disp_bound;
    const double stretch = std::max({ratio[0], ratio[1], ratio[2]});
    bound = stretch * (bound + dt_ * std::sqrt(vmax2)) * (1.0 + 1e-10) + 1e-13;
    if (bound <= list_.allowed_displacement(p_.cell, p_.size())) return false;
    double largest2 = 0.0;
    if (list_.needs_rebuild(p_.cell, p_.r, i0, i1, &largest2)) return true;
    bound = std::sqrt(largest2) * (1.0 + 1e-10) + 1e-13;
    return false;
}

Engine::KickArrays Engine::kick_arrays() {
    // Locals, not members, in the loops (drift(): stores could alias them).
    return {p_.v.data(),
            p_.omega.data(),
            force_.data(),
            torque_.data(),
            modes_.external_force.empty() ? nullptr : modes_.external_force.data(),
            modes_.frozen.empty() ? nullptr : modes_.frozen.data(),
            dt_over_m_.data(),
            dt_over_I_.data()};
}

inline bool Engine::kick_sphere(const KickArrays& k, int i, Vec3& vmid) {
    if (k.frozen != nullptr && k.frozen[i]) {
        k.v[i].setZero();
        k.w[i].setZero();
        return false;
    }
    Vec3 F = k.force[i];
    if (k.external != nullptr) F += k.external[i];
    const Vec3 vold = k.v[i];
    const Vec3 vnew = vold + k.dt_over_m[i] * F;
    k.v[i] = vnew;
    k.w[i] += k.dt_over_I[i] * k.torque[i];
    vmid = 0.5 * (vold + vnew);
    return true;
}

void Engine::kick(int i0, int i1, Eigen::Matrix3d& mvv) {
    // The kinetic stress uses the mean of the two half-step velocities (time t); m v v^T is
    // added to mvv sphere by sphere in sphere order (run_threads() passes the sum of the lower
    // ranges, so every thread count adds the same terms in the same order).
    const KickArrays k = kick_arrays();
    const double* mass = mass_.data();
#if defined(__x86_64__)
    if (isa_ == contact::Isa::avx512 && k.frozen == nullptr &&
        k.external == nullptr) { // 8 spheres per instruction, into mvv's storage
        // (Addresses by arithmetic: i0 may be the end of the arrays, an empty range.)
        integrate_detail::kick_avx512(
            reinterpret_cast<double*>(k.v + i0), reinterpret_cast<double*>(k.w + i0),
            reinterpret_cast<const double*>(k.force + i0),
            reinterpret_cast<const double*>(k.torque + i0), k.dt_over_m + i0, k.dt_over_I + i0,
            mass + i0, i1 - i0, mvv.data());
        return;
    }
#endif
    Eigen::Matrix3d acc = mvv; // in registers, not a chain through memory: the same additions
    for (int i = i0; i < i1; ++i) {
        Vec3 vmid;
        if (kick_sphere(k, i, vmid)) acc.noalias() += mass[i] * vmid * vmid.transpose();
    }
    mvv = acc;
}

void Engine::kick_store(int i0, int i1) {
    // kick()'s velocity updates, each sphere's vmid stored (vmid_) for kinetic_sum(), which
    // skips the frozen spheres as kick() does.
    const KickArrays k = kick_arrays();
    Vec3* vmid = vmid_.data();
#if defined(__x86_64__)
    if (isa_ == contact::Isa::avx512 && k.frozen == nullptr && k.external == nullptr) {
        integrate_detail::kick_store_avx512(
            reinterpret_cast<double*>(k.v + i0), reinterpret_cast<double*>(k.w + i0),
            reinterpret_cast<const double*>(k.force + i0),
            reinterpret_cast<const double*>(k.torque + i0), k.dt_over_m + i0, k.dt_over_I + i0,
            i1 - i0, reinterpret_cast<double*>(vmid + i0));
        return;
    }
#endif
    for (int i = i0; i < i1; ++i)
        kick_sphere(k, i, vmid[i]);
}

void Engine::kinetic_sum(int i0, int i1, Eigen::Matrix3d& mvv) const {
    // kick()'s sum from the stored vmid: the same products added in the same order.
    const char* frozen = modes_.frozen.empty() ? nullptr : modes_.frozen.data();
    const double* mass = mass_.data();
    const Vec3* vmid = vmid_.data();
#if defined(__x86_64__)
    if (isa_ == contact::Isa::avx512 && frozen == nullptr) {
        integrate_detail::kinetic_sum_avx512(reinterpret_cast<const double*>(vmid + i0), mass + i0,
                                             i1 - i0, mvv.data());
        return;
    }
#endif
    Eigen::Matrix3d acc = mvv;
    for (int i = i0; i < i1; ++i) {
        if (frozen != nullptr && frozen[i]) continue;
        acc.noalias() += mass[i] * vmid[i] * vmid[i].transpose();
    }
    mvv = acc;
}

void Engine::finish_step(const Eigen::Matrix3d& mvv) {
    Cell& cell = p_.cell;
    const double volume = cell.volume();
    stress_ = contact::make_stress(mvv, virial_, volume);
    if (cell_moves_) {
        const Eigen::Matrix3d sigma = stress_.total();
        for (int a = 0; a < 3; ++a) {
            const AxisControl& c = axes_[static_cast<std::size_t>(a)];
            double ld = 0.0;
            if (c.kind == AxisControl::Kind::stress) {
                const double acc = volume / (cell_mass_ * cell.L[a]) * (sigma(a, a) - c.value);
                ld = cell.Ldot[a] + dt_ * acc;
                const double cap = opt_.I_max * cell.L[a];
                ld = std::clamp(ld, -cap, cap);
            } else if (c.kind == AxisControl::Kind::strain_rate) {
                ld = c.value * cell.L[a];
            }
            cell.Ldot[a] = ld;
            max_rate_ = std::max(max_rate_, std::abs(ld / cell.L[a]));
        }
    }
    p_.time += dt_;
    ++p_.steps;
}

void Engine::run(long steps) {
    if (opt_.threads > 1) {
        run_threads(steps);
        return;
    }
    per_thread_.assign(1, PerThread{std::numeric_limits<double>::infinity()});
    for (long s = 0; s < steps; ++s)
        step_one();
}

void Engine::step_one() {
    const int n = static_cast<int>(p_.size());
    const Vec3 ratio = drift_cell();
    const double vmax2 = drift(0, n, ratio);
    if (rebuild_due(0, 0, n, ratio, vmax2)) {
        list_.build(p_.cell, p_.r, p_.R, opt_.skin, &active_);
        after_build();
    }
    compute_forces();
    Eigen::Matrix3d mvv = Eigen::Matrix3d::Zero();
    kick(0, n, mvv);
    finish_step(mvv);
}

namespace {
/// How long a thread of run_threads() spins before it yields the core: a step's waits are tens
/// of microseconds, but with more threads than cores the thread waited for may not be running.
inline long spin_limit(int threads) {
    return threads <= omp_get_num_procs() ? (1L << 14) : 16L;
}

/// One poll of a wait: a pause while under the limit, then a yield of the core.
inline void poll(long& polls, long limit) {
    if (polls++ < limit) {
#if defined(__x86_64__)
        _mm_pause();
#endif
    } else {
        std::this_thread::yield();
    }
}

/// A barrier of the threads of one parallel region that spins (with a pause) instead of
/// sleeping: libgomp's barrier makes a futex system call at every release, which costs more
/// than a step's wait here (docs/PERFORMANCE.md).
class SpinBarrier {
  public:
    explicit SpinBarrier(int threads) : threads_(threads), limit_(spin_limit(threads)) {}
    void wait() {
        const long gen = generation_.load(std::memory_order_acquire);
        if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == threads_) {
            arrived_.store(0, std::memory_order_relaxed);
            generation_.store(gen + 1, std::memory_order_release);
            return;
        }
        for (long polls = 0; generation_.load(std::memory_order_acquire) == gen;)
            poll(polls, limit_);
    }
    long limit() const { return limit_; }

  private:
    const int threads_;
    const long limit_;
    alignas(64) std::atomic<int> arrived_{0};
    alignas(64) std::atomic<long> generation_{0};
};

/// One link of the chain of partial sums in run_threads(): thread t's m v v^T over the spheres
/// of threads 0..t and its virial over their blocks, and the step they belong to. Cache lines
/// of its own.
struct alignas(64) KineticLink {
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d virial = Eigen::Matrix3d::Zero();
    std::atomic<long> step{-1};
};

/// Waits until the link holds step s: another thread of the same parallel region stores it
/// within the same step.
inline void wait_for(const KineticLink& link, long s, long limit) {
    for (long polls = 0; link.step.load(std::memory_order_acquire) != s;)
        poll(polls, limit);
}
} // namespace

void Engine::run_threads(long steps) {
    // One parallel region for all the steps. Each thread drifts, tests and kicks the spheres of
    // its own rows (bounds_) and runs the pair passes of those rows and of its imported pairs,
    // summing its spheres' forces whole (engine.hpp). m v v^T is a chain: thread 0 kicks its
    // spheres summing from zero; thread t > 0 kicks its spheres, waits for thread t - 1's sum and
    // adds its spheres' terms to it; the virial blocks are summed along the same chain; the last
    // thread updates the cell.
    // Every floating-point operation is the one of step_one(), in the same order: the same bits
    // for any thread count. Three barriers per step: after the drift (the rebuild decision; the
    // positions complete), after the pair passes (no thread reads the velocities any more), after
    // the cell; one more after a list rebuild.
    if (steps <= 0) return;
    const int nt = opt_.threads;
    vmid_.resize(p_.size());
    per_thread_.assign(nt, PerThread{std::numeric_limits<double>::infinity()});
    const auto chain = std::make_unique<KineticLink[]>(nt);
    SpinBarrier barrier(nt);
    const Cell cell_before = p_.cell; // restored if the team is short (below)
    Vec3 ratio = drift_cell();
    std::exception_ptr error;
    bool stop = false;
    bool short_team = false;
#pragma omp parallel num_threads(nt)
    {
        const int t = omp_get_thread_num();
        // Every range of rows needs its thread, and the barriers wait for nt arrivals: with
        // fewer (a region nested in another, OMP_THREAD_LIMIT, OMP_DYNAMIC) no step is run.
        const bool team_complete = omp_get_num_threads() == nt;
        if (!team_complete && t == 0) {
            short_team = true;
            error = std::make_exception_ptr(std::runtime_error(
                "md::Engine: asked for " + std::to_string(nt) + " threads, OpenMP gave " +
                std::to_string(omp_get_num_threads()) +
                " (a run inside another parallel region, OMP_THREAD_LIMIT or OMP_DYNAMIC); "
                "run with --threads " +
                std::to_string(omp_get_num_threads()) + " or without the limit"));
        }
        for (long s = 0; team_complete && s < steps; ++s) {
            {
                const int a = bounds_[t], b = bounds_[t + 1];
                prefetch_shared_for_write(t, true);
                const double vmax2 = drift(a, b, ratio);
                per_thread_[t].rebuild = rebuild_due(t, a, b, ratio, vmax2);
            }
            barrier.wait();
            if (std::any_of(per_thread_.begin(), per_thread_.end(),
                            [](const PerThread& pt) { return pt.rebuild; })) {
                if (t == 0) {
                    try {
                        list_.build(p_.cell, p_.r, p_.R, opt_.skin, &active_);
                        after_build();
                    } catch (...) {
                        error = std::current_exception();
                        stop = true;
                    }
                }
                barrier.wait(); // bounds_ may have changed
            }
            if (stop) break; // every thread reads it after the same barrier
            // Each thread zeroes its spheres' sums and its virial blocks (those that begin in its
            // rows: a thread left without rows at n, a small packing, has none), after the
            // rebuild that may move them.
            const int a = bounds_[t], b = bounds_[t + 1], c = split_[t];
            std::fill(force_.begin() + a, force_.begin() + b, Vec3::Zero());
            std::fill(torque_.begin() + a, torque_.begin() + b, Vec3::Zero());
            const int blk0 = (a + kVirialBlock - 1) / kVirialBlock;
            const int blk1 = (b + kVirialBlock - 1) / kVirialBlock;
            for (int blk = blk0; blk < blk1; ++blk)
                virial_blocks_[blk].setZero();
            // The rows' second part first: 1.5 % faster on two threads than in order (bench
            // iso-compress, docs/PERFORMANCE.md); the rows that read the other threads' spheres
            // lie at both ends of a renumbered range.
            const PairSet all = list_pairs();
            Imports& im = imports_[t];
            const PairSet imp = im.pairs();
            find_touching(all, list_.start[c], list_.start[b], touching_b_[t]);
            find_touching(all, list_.start[a], list_.start[c], touching_[t]);
            find_touching(imp, 0, static_cast<int>(im.nbr.size()), touching_imp_[t]);
            auto passes = [&](auto friction) { // imported pairs first, then the rows in order
                constexpr bool F = decltype(friction)::value;
                contact_pass<true, F>(imp, touching_imp_[t], b);
                contact_pass<false, F>(all, touching_[t], b);
                contact_pass<false, F>(all, touching_b_[t], b);
            };
            if (law_.mu > 0.0)
                passes(std::true_type{});
            else
                passes(std::false_type{});
            barrier.wait();
            prefetch_shared_for_write(t, false);
            KineticLink& mine = chain[t];
            // The virial goes down the chain too, each thread adding its own blocks.
            if (t == 0) {
                mine.sum.setZero();
                kick(a, b, mine.sum);
                mine.virial.setZero();
                add_virial_blocks(blk0, blk1, mine.virial);
            } else {
                kick_store(a, b);
                const KineticLink& lower = chain[t - 1];
                wait_for(lower, s, barrier.limit());
                mine.sum = lower.sum;
                kinetic_sum(a, b, mine.sum);
                mine.virial = lower.virial;
                add_virial_blocks(blk0, blk1, mine.virial);
            }
            mine.step.store(s, std::memory_order_release);
            if (t == nt - 1) {
                virial_ = mine.virial;
                finish_step(mine.sum);
                if (s + 1 < steps) ratio = drift_cell();
            }
            barrier.wait();
        }
    }
    if (short_team) p_.cell = cell_before; // no step was run
    if (error) std::rethrow_exception(error);
}

void Engine::sync_contacts() {
    make_lazy_histories();
    p_.contacts.clear();
    const int n = static_cast<int>(p_.size());
    for (int i = 0; i < n; ++i)
        for (int k = list_.start[i]; k < list_.start[i + 1]; ++k) {
            const auto& h = list_.hist[k];
            if (h.h > 0.0) {
                const int j = list_.nbr[k];
                const double Rstar = contact::Law::reduced_radius(p_.R[i], p_.R[j]);
                p_.contacts.push_back({i, j, h.T, h.n, law_.normal_force(h.h, Rstar), h.h});
            }
        }
}

} // namespace granpack::md
