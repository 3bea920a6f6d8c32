// Engine's table of vector loops (engine.hpp, Engine::Kernels), filled once for the kernel ISA
// (contact::kernel_isa(), which honours GRANPACK_KERNEL) and the modes: the AVX-512 drift, pass 1
// and kick (integrate_avx512.cpp, touching_avx512.cpp) where they apply, the scalar loops of
// engine.cpp everywhere else. AVX2 has a lane kernel only (contact/); its other loops are scalar.
#include "md/engine.hpp"
#include "md/integrate.hpp"
#include "md/touching.hpp"

namespace granpack::md {

Engine::Kernels Engine::Kernels::choose(contact::Isa isa, bool frozen, bool external) {
    Kernels k{&drift_scalar,      &touching_scalar,    &kick_scalar,
              &kick_store_scalar, &kinetic_sum_scalar, isa};
#if defined(__x86_64__)
    if (isa != contact::Isa::avx512) return k;
    // The vector loops skip no sphere and add no external force: with frozen spheres (drift,
    // pass 1, kick, kinetic sum) or an external force (kick), the scalar loop stays. Addresses
    // by arithmetic: i0 may be the end of the arrays, an empty range.
    if (!frozen) {
        k.drift = [](const Spheres& s, int i0, int i1, const Vec3& ratio, const Vec3& L,
                     double dt) { // 8 spheres per instruction
            return integrate_detail::drift_avx512(reinterpret_cast<double*>(s.r + i0),
                                                  reinterpret_cast<double*>(s.v + i0), i1 - i0,
                                                  ratio.data(), L.data(), dt);
        };
        k.touching = [](const TouchingInput& in, const PairSet& ps, int k0, int k1,
                        Touching& buf) { // 8 pairs per instruction
            const touching_detail::Input vin{reinterpret_cast<const double*>(in.r),
                                             in.n,
                                             in.R,
                                             in.contact_mono,
                                             ps.nbr,
                                             ps.row,
                                             ps.active,
                                             {in.L[0], in.L[1], in.L[2]},
                                             {in.half[0], in.half[1], in.half[2]},
                                             in.allow_new};
            int n_opened = 0;
            buf.count = touching_detail::run_avx512(vin, k0, k1, buf.k.data(), buf.i.data(),
                                                    buf.dx.data(), buf.dy.data(), buf.dz.data(),
                                                    buf.opened.data(), &n_opened);
            for (int u = 0; u < n_opened; ++u) { // rare: contacts that opened
                const int kk = buf.opened[u];
                ps.hist[kk] = contact::History{};
                ps.active[kk] = 0;
            }
        };
        k.kinetic_sum = [](const Spheres& s, int i0, int i1, Eigen::Matrix3d& mvv) {
            integrate_detail::kinetic_sum_avx512(reinterpret_cast<const double*>(s.vmid + i0),
                                                 s.mass + i0, i1 - i0, mvv.data());
        };
    }
    if (!frozen && !external) {
        k.kick = [](const Spheres& s, int i0, int i1, Eigen::Matrix3d& mvv) { // into mvv
            integrate_detail::kick_avx512(
                reinterpret_cast<double*>(s.v + i0), reinterpret_cast<double*>(s.w + i0),
                reinterpret_cast<const double*>(s.force + i0),
                reinterpret_cast<const double*>(s.torque + i0), s.dt_over_m + i0, s.dt_over_I + i0,
                s.mass + i0, i1 - i0, mvv.data());
        };
        k.kick_store = [](const Spheres& s, int i0, int i1) {
            integrate_detail::kick_store_avx512(
                reinterpret_cast<double*>(s.v + i0), reinterpret_cast<double*>(s.w + i0),
                reinterpret_cast<const double*>(s.force + i0),
                reinterpret_cast<const double*>(s.torque + i0), s.dt_over_m + i0, s.dt_over_I + i0,
                i1 - i0, reinterpret_cast<double*>(s.vmid + i0));
        };
    }
#else
    (void)frozen;
    (void)external;
#endif
    return k;
}

} // namespace granpack::md
