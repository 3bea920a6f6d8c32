// The drift and the kick on 8 spheres per instruction (integrate.hpp). Compiled with
// -mavx512f -ffp-contract=off; engine_kernels.cpp puts them in the Engine's table
// when contact::kernel_isa() is avx512.
// Eight spheres are 24 doubles, three vectors, in which component a of sphere k sits at lane
// 3k + a: the cell's ratio and lengths are laid out in the same pattern, so the updates run
// on the stored order; only the per-sphere scalars (dt/m, dt/I, m) are spread to it, and the
// per-sphere sums (|v|^2, m v v^T) gather their three lanes with permutations.
#include "md/integrate.hpp"

#if defined(__x86_64__)
#include <immintrin.h>

namespace granpack::md::integrate_detail {

namespace {

// Full-mask forms with a zero pass-through: the same results as _mm512_max_pd and
// _mm512_permutexvar_pd, whose undefined pass-through trips GCC 12's -Wmaybe-uninitialized.
inline __m512d max8(__m512d a, __m512d b) {
    return _mm512_maskz_max_pd(0xFF, a, b);
}
inline __m512d spread(__m512i idx, __m512d x) {
    return _mm512_maskz_permutexvar_pd(0xFF, idx, x);
}

/// The pattern of component values c[0..2] over vector q of a block: lane l is c[(8q+l) % 3].
inline __m512d pattern(const double c[3], int q) {
    alignas(64) double x[8];
    for (int l = 0; l < 8; ++l)
        x[l] = c[(8 * q + l) % 3];
    return _mm512_load_pd(x);
}

/// Index vector of permutexvar that spreads per-sphere scalars s[0..7] over vector q: lane l
/// gets s[(8q+l) / 3].
inline __m512i spread_index(int q) {
    alignas(64) long long x[8];
    for (int l = 0; l < 8; ++l)
        x[l] = (8 * q + l) / 3;
    return _mm512_load_si512(x);
}

/// Component a of spheres 0..7 from the three vectors of a block, in two permutations:
/// lanes whose flat index 3k + a is below 16 come from (b0, b1), the others from b2.
struct Transpose {
    __m512i first[3], second[3];
    Transpose() {
        for (int a = 0; a < 3; ++a) {
            alignas(64) long long i1[8], i2[8];
            for (int k = 0; k < 8; ++k) {
                const int f = 3 * k + a;
                i1[k] = f < 16 ? f : 0;
                i2[k] = f < 16 ? k : 8 + (f - 16);
            }
            first[a] = _mm512_load_si512(i1);
            second[a] = _mm512_load_si512(i2);
        }
    }
    __m512d component(int a, __m512d b0, __m512d b1, __m512d b2) const {
        return _mm512_permutex2var_pd(_mm512_permutex2var_pd(b0, first[a], b1), second[a], b2);
    }
};

/// The scalar loop's wrap: if x >= L, x - L; else if x < 0, x + L; else x.
inline __m512d wrap(__m512d x, __m512d L) {
    const __mmask8 up = _mm512_cmp_pd_mask(x, L, _CMP_GE_OQ);
    const __mmask8 down =
        static_cast<__mmask8>(_mm512_cmp_pd_mask(x, _mm512_setzero_pd(), _CMP_LT_OQ) & ~up);
    x = _mm512_mask_sub_pd(x, up, x, L);
    return _mm512_mask_add_pd(x, down, x, L);
}

inline double wrap1(double x, double L) {
    if (x >= L) return x - L;
    if (x < 0.0) return x + L;
    return x;
}

} // namespace

double drift_avx512(double* r, double* v, int n, const double ratio[3], const double L[3],
                    double dt) {
    const __m512d R0 = pattern(ratio, 0), R1 = pattern(ratio, 1), R2 = pattern(ratio, 2);
    const __m512d L0 = pattern(L, 0), L1 = pattern(L, 1), L2 = pattern(L, 2);
    const __m512d dtv = _mm512_set1_pd(dt);
    const Transpose tr;
    __m512d vmax = _mm512_setzero_pd();
    int i = 0;
    for (; i + 8 <= n; i += 8) {
        double* rb = r + 3 * i;
        double* vb = v + 3 * i;
        const __m512d v0 = _mm512_loadu_pd(vb), v1 = _mm512_loadu_pd(vb + 8),
                      v2 = _mm512_loadu_pd(vb + 16);
        // |v|^2 per sphere: (x x + y y) + z z, as Eigen's squaredNorm.
        const __m512d s0 = _mm512_mul_pd(v0, v0), s1 = _mm512_mul_pd(v1, v1),
                      s2 = _mm512_mul_pd(v2, v2);
        const __m512d sq =
            _mm512_add_pd(_mm512_add_pd(tr.component(0, s0, s1, s2), tr.component(1, s0, s1, s2)),
                          tr.component(2, s0, s1, s2));
        vmax = max8(sq, vmax); // a NaN sq leaves vmax: std::max(vmax, sq)
        auto pos = [&](double* p, __m512d vq, __m512d Rq, __m512d Lq) {
            const __m512d x =
                _mm512_mul_pd(Rq, _mm512_add_pd(_mm512_loadu_pd(p), _mm512_mul_pd(dtv, vq)));
            _mm512_storeu_pd(p, wrap(x, Lq));
        };
        pos(rb, v0, R0, L0);
        pos(rb + 8, v1, R1, L1);
        pos(rb + 16, v2, R2, L2);
        _mm512_storeu_pd(vb, _mm512_mul_pd(R0, v0));
        _mm512_storeu_pd(vb + 8, _mm512_mul_pd(R1, v1));
        _mm512_storeu_pd(vb + 16, _mm512_mul_pd(R2, v2));
    }
    alignas(64) double lanes[8];
    _mm512_store_pd(lanes, vmax);
    double vmax2 = 0.0; // the lanes are not NaN: any order
    for (const double x : lanes)
        vmax2 = vmax2 < x ? x : vmax2;
    for (; i < n; ++i) {
        double* ri = r + 3 * i;
        double* vi = v + 3 * i;
        const double sq = (vi[0] * vi[0] + vi[1] * vi[1]) + vi[2] * vi[2];
        vmax2 = vmax2 < sq ? sq : vmax2;
        for (int a = 0; a < 3; ++a) {
            ri[a] = wrap1(ratio[a] * (ri[a] + dt * vi[a]), L[a]);
            vi[a] = ratio[a] * vi[a];
        }
    }
    return vmax2;
}

namespace {

/// m v v^T added sphere by sphere, in sphere order, into the column-major mvv (kick_avx512).
/// Per sphere k of a block, the first eight products in the order of mvv (mv_0 v_0, mv_1 v_0,
/// mv_2 v_0, mv_0 v_1, ..., mv_1 v_2) come from lanes 3k + (0, 1, 2, 0, 1, 2, 0, 1) of m v and
/// 3k + (0, 0, 0, 1, 1, 1, 2, 2) of v; the ninth (mv_2 v_2) apart.
class KineticSum {
  public:
    explicit KineticSum(const double mvv[9]) {
        for (int k = 0; k < 8; ++k) {
            alignas(64) long long xa[8], xb[8];
            const int pa[8] = {0, 1, 2, 0, 1, 2, 0, 1}, pb[8] = {0, 0, 0, 1, 1, 1, 2, 2};
            for (int l = 0; l < 8; ++l) {
                xa[l] = 3 * k + pa[l];
                xb[l] = 3 * k + pb[l];
            }
            ia_[k] = _mm512_load_si512(xa);
            ib_[k] = _mm512_load_si512(xb);
        }
        alignas(64) double acc8[8] = {mvv[0], mvv[1], mvv[2], mvv[3],
                                      mvv[4], mvv[5], mvv[6], mvv[7]};
        acc_ = _mm512_load_pd(acc8);
        acc22_ = mvv[8];
    }
    /// The eight spheres of a block: vm and mv hold their vmid and m vmid (24 doubles each,
    /// 64-byte aligned, 32 long).
    void add_block(const double* vm, const double* mv) {
        const __m512d vm0 = _mm512_load_pd(vm), vm1 = _mm512_load_pd(vm + 8),
                      vm2 = _mm512_load_pd(vm + 16);
        const __m512d mv0 = _mm512_load_pd(mv), mv1 = _mm512_load_pd(mv + 8),
                      mv2 = _mm512_load_pd(mv + 16);
        for (int k = 0; k < 8; ++k) {
            // Lanes 3k .. 3k + 2 lie in vectors (3k) / 8 and the next.
            const int q = (3 * k) / 8;
            const __m512d a0 = q == 0 ? mv0 : (q == 1 ? mv1 : mv2);
            const __m512d a1 = q == 0 ? mv1 : mv2;
            const __m512d b0 = q == 0 ? vm0 : (q == 1 ? vm1 : vm2);
            const __m512d b1 = q == 0 ? vm1 : vm2;
            const __m512i sa = _mm512_sub_epi64(ia_[k], _mm512_set1_epi64(8 * q));
            const __m512i sb = _mm512_sub_epi64(ib_[k], _mm512_set1_epi64(8 * q));
            const __m512d A = _mm512_permutex2var_pd(a0, sa, a1);
            const __m512d B = _mm512_permutex2var_pd(b0, sb, b1);
            acc_ = _mm512_add_pd(acc_, _mm512_mul_pd(A, B));
            acc22_ += mv[3 * k + 2] * vm[3 * k + 2];
        }
    }
    /// The sums so far into mvv, then one sphere more, as the scalar loop adds it.
    void store(double mvv[9]) const {
        alignas(64) double acc8[8];
        _mm512_store_pd(acc8, acc_);
        for (int e = 0; e < 8; ++e)
            mvv[e] = acc8[e];
        mvv[8] = acc22_;
    }
    static void add_one(const double mvi[3], const double vmid[3], double mvv[9]) {
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                mvv[a + 3 * b] += mvi[a] * vmid[b];
    }

  private:
    __m512i ia_[8], ib_[8];
    __m512d acc_;
    double acc22_;
};

/// v += dt_over_m F and w += dt_over_I Q for the block of 8 spheres at i; its vmid into vm and,
/// WithMass, m vmid into mv (24 aligned doubles).
template <bool WithMass>
inline void kick_block(const __m512i S[3], double* v, double* w, const double* F, const double* Q,
                       const double* dt_over_m, const double* dt_over_I, int i, double* vm,
                       const double* mass, double* mv) {
    const __m512d half = _mm512_set1_pd(0.5);
    const __m512d dm8 = _mm512_loadu_pd(dt_over_m + i);
    const __m512d dI8 = _mm512_loadu_pd(dt_over_I + i);
    __m512d m8 = _mm512_setzero_pd();
    if constexpr (WithMass) m8 = _mm512_loadu_pd(mass + i);
    for (int q = 0; q < 3; ++q) {
        const int o = 3 * i + 8 * q;
        const __m512d vold = _mm512_loadu_pd(v + o);
        const __m512d vnew =
            _mm512_add_pd(vold, _mm512_mul_pd(spread(S[q], dm8), _mm512_loadu_pd(F + o)));
        _mm512_storeu_pd(v + o, vnew);
        const __m512d wn = _mm512_add_pd(_mm512_loadu_pd(w + o),
                                         _mm512_mul_pd(spread(S[q], dI8), _mm512_loadu_pd(Q + o)));
        _mm512_storeu_pd(w + o, wn);
        const __m512d vmid = _mm512_mul_pd(half, _mm512_add_pd(vold, vnew));
        _mm512_storeu_pd(vm + 8 * q, vmid);
        if constexpr (WithMass) _mm512_store_pd(mv + 8 * q, _mm512_mul_pd(spread(S[q], m8), vmid));
    }
}

/// The scalar loop of one sphere: its velocities, and its vmid (and, WithMass, m vmid) into
/// vmid (mvi).
template <bool WithMass>
inline void kick_one(double* v, double* w, const double* F, const double* Q,
                     const double* dt_over_m, const double* dt_over_I, int i, double vmid[3],
                     const double* mass, double mvi[3]) {
    double* vi = v + 3 * i;
    double* wi = w + 3 * i;
    for (int a = 0; a < 3; ++a) {
        const double vold = vi[a];
        const double vnew = vold + dt_over_m[i] * F[3 * i + a];
        vi[a] = vnew;
        wi[a] = wi[a] + dt_over_I[i] * Q[3 * i + a];
        vmid[a] = 0.5 * (vold + vnew);
        if constexpr (WithMass) mvi[a] = mass[i] * vmid[a];
    }
}

} // namespace

void kick_avx512(double* v, double* w, const double* F, const double* Q, const double* dt_over_m,
                 const double* dt_over_I, const double* mass, int n, double mvv[9]) {
    const __m512i S[3] = {spread_index(0), spread_index(1), spread_index(2)};
    KineticSum sum(mvv);
    int i = 0;
    for (; i + 8 <= n; i += 8) {
        alignas(64) double vm[32], mv[32]; // vmid and m vmid of the block (+8: whole loads)
        kick_block<true>(S, v, w, F, Q, dt_over_m, dt_over_I, i, vm, mass, mv);
        sum.add_block(vm, mv); // sphere by sphere, in order: the scalar loop's sums
    }
    sum.store(mvv);
    for (; i < n; ++i) {
        double vmid[3], mvi[3];
        kick_one<true>(v, w, F, Q, dt_over_m, dt_over_I, i, vmid, mass, mvi);
        KineticSum::add_one(mvi, vmid, mvv);
    }
}

void kick_store_avx512(double* v, double* w, const double* F, const double* Q,
                       const double* dt_over_m, const double* dt_over_I, int n, double* vmid) {
    const __m512i S[3] = {spread_index(0), spread_index(1), spread_index(2)};
    int i = 0;
    for (; i + 8 <= n; i += 8)
        kick_block<false>(S, v, w, F, Q, dt_over_m, dt_over_I, i, vmid + 3 * i, nullptr, nullptr);
    for (; i < n; ++i)
        kick_one<false>(v, w, F, Q, dt_over_m, dt_over_I, i, vmid + 3 * i, nullptr, nullptr);
}

void kinetic_sum_avx512(const double* vmid, const double* mass, int n, double mvv[9]) {
    const __m512i S[3] = {spread_index(0), spread_index(1), spread_index(2)};
    KineticSum sum(mvv);
    int i = 0;
    for (; i + 8 <= n; i += 8) {
        alignas(64) double vm[32], mv[32];
        const __m512d m8 = _mm512_loadu_pd(mass + i);
        for (int q = 0; q < 3; ++q) {
            const __m512d x = _mm512_loadu_pd(vmid + 3 * i + 8 * q);
            _mm512_store_pd(vm + 8 * q, x);
            _mm512_store_pd(mv + 8 * q, _mm512_mul_pd(spread(S[q], m8), x));
        }
        sum.add_block(vm, mv);
    }
    sum.store(mvv);
    for (; i < n; ++i) {
        const double* x = vmid + 3 * i;
        const double mvi[3] = {mass[i] * x[0], mass[i] * x[1], mass[i] * x[2]};
        KineticSum::add_one(mvi, x, mvv);
    }
}

} // namespace granpack::md::integrate_detail

#endif
