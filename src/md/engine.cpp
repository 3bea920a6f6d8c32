// The serial physics of Engine (engine.hpp): one step, top to bottom (run, step_one), and its
// parts in that order: drift of the cell and of the spheres, the list's rebuild check, the
// forces (pass 1, the touching test, and pass 2, the contact law), the kick, the cell's update.
// The loops with vector versions are the scalar ones of Engine::Kernels, the reference those
// give the same bits as (engine_kernels.cpp picks them); the threads' step runs the same parts
// (engine_threads.cpp).
#include "md/engine.hpp"

#include "md/equilibrium.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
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
    choose_kernels();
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
    choose_kernels(); // the vector loops skip no sphere: the scalar ones from now on
}

void Engine::choose_kernels() {
    kernels_ = Kernels::choose(isa_, !modes_.frozen.empty(), !modes_.external_force.empty());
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
    // One thread; run_threads() runs the same parts, each thread on its own spheres and rows.
    const int n = static_cast<int>(p_.size());
    const Vec3 ratio = drift_cell();
    const double vmax2 = kernels_.drift(spheres(), 0, n, ratio, p_.cell.L, dt_);
    if (rebuild_due(0, 0, n, ratio, vmax2)) rebuild_list();
    compute_forces();
    Eigen::Matrix3d mvv = Eigen::Matrix3d::Zero();
    kernels_.kick(spheres(), 0, n, mvv);
    update_cell(mvv);
}

// The drift.

Vec3 Engine::drift_cell() {
    // L += dt L'; the spheres' positions and velocities scale with the cell (Kernels::drift).
    Vec3 ratio(1.0, 1.0, 1.0);
    if (cell_moves_) {
        Cell& cell = p_.cell;
        const Vec3 Lnew = cell.L + dt_ * cell.Ldot;
        ratio = Lnew.cwiseQuotient(cell.L);
        cell.L = Lnew;
    }
    return ratio;
}

double Engine::Kernels::drift_scalar(const Spheres& s, int i0, int i1, const Vec3& ratio,
                                     const Vec3& cell_L, double dt) {
    // s += dt s'. In physical storage r = L s and v = L s'. The cell and the arrays are read into
    // locals once: the stores into r and v could otherwise alias them, and the compiler would read
    // them again for every sphere (the same operations, the same bits).
    const Vec3 L = cell_L;
    Vec3* r = s.r;
    Vec3* v = s.v;
    const char* frozen = s.frozen;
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

// The rebuild check.

bool Engine::rebuild_due(int t, int i0, int i1, const Vec3& ratio, double vmax2) {
    // The displacement D = L (s - s0) of a sphere becomes ratio (D + dt v) in a step (the drift:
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

void Engine::rebuild_list() {
    list_.build(p_.cell, p_.r, p_.R, opt_.skin, &active_);
    after_build();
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
    if (opt_.threads > 1)
        after_build_threads();
    else
        touching_[0].reserve(static_cast<int>(np));
}

// The forces.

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

Engine::TouchingInput Engine::touching_input() const {
    const double* R = p_.R.data();
    return {p_.r.data(),
            static_cast<int>(p_.size()),
            R,
            mono_ ? R[0] + R[0] : 0.0,
            p_.cell.L,
            0.5 * p_.cell.L,
            modes_.frozen.empty() ? nullptr : modes_.frozen.data(),
            !modes_.no_new_contacts};
}

void Engine::find_touching(const PairSet& ps, int k0, int k1, Touching& buf) {
    kernels_.touching(touching_input(), ps, k0, k1, buf);
}

void Engine::Kernels::touching_scalar(const TouchingInput& in, const PairSet& ps, int k0, int k1,
                                      Touching& buf) {
    const Vec3 L = in.L, half = in.half;
    const Vec3* r = in.r;
    const double* R = in.R;
    const int* nbr = ps.nbr;
    const int* row = ps.row;
    int* bk = buf.k.data();
    int* bi = buf.i.data();
    double *bx = buf.dx.data(), *by = buf.dy.data(), *bz = buf.dz.data();
    unsigned char* active = ps.active;
    // Pairs of two frozen spheres move nothing: they are not evaluated, and their histories
    // are kept as they were (their geometry cannot change).
    const char* fz = in.frozen;
    const bool allow_new = in.allow_new;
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
        contact::evaluate_lanes(kernels_.lanes, law_, dt_, ln, nc);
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

// compute_forces() runs the one-thread variants, run_threads() all four.
template void Engine::contact_pass<false, false>(const PairSet&, Touching&, int);
template void Engine::contact_pass<false, true>(const PairSet&, Touching&, int);
template void Engine::contact_pass<true, false>(const PairSet&, Touching&, int);
template void Engine::contact_pass<true, true>(const PairSet&, Touching&, int);

void Engine::add_virial_blocks(int b0, int b1, Eigen::Matrix3d& W) const {
    for (int b = b0; b < b1; ++b)
        W += virial_blocks_[b];
}

// The kick.

Engine::Spheres Engine::spheres() {
    return {p_.r.data(),
            p_.v.data(),
            p_.omega.data(),
            force_.data(),
            torque_.data(),
            modes_.external_force.empty() ? nullptr : modes_.external_force.data(),
            modes_.frozen.empty() ? nullptr : modes_.frozen.data(),
            dt_over_m_.data(),
            dt_over_I_.data(),
            mass_.data(),
            vmid_.data()};
}

inline bool Engine::Kernels::kick_sphere(const Spheres& k, int i, Vec3& vmid) {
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

void Engine::Kernels::kick_scalar(const Spheres& k, int i0, int i1, Eigen::Matrix3d& mvv) {
    // The kinetic stress uses the mean of the two half-step velocities (time t); m v v^T is
    // added to mvv sphere by sphere in sphere order (with threads, along the chain of
    // run_threads(), so every thread count adds the same terms in the same order).
    const double* mass = k.mass;
    Eigen::Matrix3d acc = mvv; // in registers, not a chain through memory: the same additions
    for (int i = i0; i < i1; ++i) {
        Vec3 vmid;
        if (kick_sphere(k, i, vmid)) acc.noalias() += mass[i] * vmid * vmid.transpose();
    }
    mvv = acc;
}

void Engine::Kernels::kick_store_scalar(const Spheres& k, int i0, int i1) {
    // kick's velocity updates, each sphere's vmid stored for kinetic_sum, which skips the frozen
    // spheres as kick does.
    Vec3* vmid = k.vmid;
    for (int i = i0; i < i1; ++i)
        kick_sphere(k, i, vmid[i]);
}

void Engine::Kernels::kinetic_sum_scalar(const Spheres& s, int i0, int i1, Eigen::Matrix3d& mvv) {
    // kick's sum from the stored vmid: the same products added in the same order.
    const char* frozen = s.frozen;
    const double* mass = s.mass;
    const Vec3* vmid = s.vmid;
    Eigen::Matrix3d acc = mvv;
    for (int i = i0; i < i1; ++i) {
        if (frozen != nullptr && frozen[i]) continue;
        acc.noalias() += mass[i] * vmid[i] * vmid[i].transpose();
    }
    mvv = acc;
}

// The cell.

void Engine::update_cell(const Eigen::Matrix3d& mvv) {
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

// Histories.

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
