// Pass 1 of the force loop on 8 listed pairs per instruction (touching.hpp). Compiled with
// -mavx512f -ffp-contract=off; engine_kernels.cpp puts it in the Engine's table
// when contact::kernel_isa() is avx512.
#include "md/touching.hpp"

#if defined(__x86_64__)
#include <immintrin.h>

namespace granpack::md::touching_detail {

int run_avx512(const Input& in, int k0, int k1, int* out_k, int* out_i, double* dx, double* dy,
               double* dz, int* opened, int* n_opened) {
    const __m512d Lx = _mm512_set1_pd(in.L[0]), Ly = _mm512_set1_pd(in.L[1]),
                  Lz = _mm512_set1_pd(in.L[2]);
    const __m512d hx = _mm512_set1_pd(in.half[0]), hy = _mm512_set1_pd(in.half[1]),
                  hz = _mm512_set1_pd(in.half[2]);
    const __m512d mhx = _mm512_set1_pd(-in.half[0]), mhy = _mm512_set1_pd(-in.half[1]),
                  mhz = _mm512_set1_pd(-in.half[2]);
    const __m256i three = _mm256_set1_epi32(3);
    const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 0, 0, 0, 0, 0, 0, 0);
    const double* r = in.r;
    // Gathers with every lane selected and a zero pass-through: the same loads as
    // _mm512_i32gather_pd, whose undefined pass-through trips GCC 12's -Wmaybe-uninitialized.
    const __m512d zero = _mm512_setzero_pd();
    auto gather = [zero](__m256i idx, const double* base) {
        return _mm512_mask_i32gather_pd(zero, 0xFF, idx, base, 8);
    };
    int m = 0, nop = 0;
    // The scalar loop's wrap: if d > half, d - L; else if d < -half, d + L; else d.
    auto wrap = [](__m512d d, __m512d h, __m512d mh, __m512d L) {
        const __mmask8 up = _mm512_cmp_pd_mask(d, h, _CMP_GT_OQ);
        const __mmask8 down = static_cast<__mmask8>(_mm512_cmp_pd_mask(d, mh, _CMP_LT_OQ) & ~up);
        d = _mm512_mask_sub_pd(d, up, d, L);
        return _mm512_mask_add_pd(d, down, d, L);
    };
    auto block = [&](const int* jp, const int* ip, const unsigned char* ap, int k, __mmask8 valid) {
        const __m256i jv = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(jp));
        const __m256i iv = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ip));
        const __m256i j3 = _mm256_mullo_epi32(jv, three), i3 = _mm256_mullo_epi32(iv, three);
        // r_i: the rows of 8 consecutive pairs are usually within 8 spheres of the first one;
        // then their positions are 24 doubles from r_{i0}, picked by permutations (the same
        // values as the gathers, which are slower).
        __m512d rix, riy, riz;
        const int i0 = ip[0];
        const __m256i di = _mm256_sub_epi32(iv, _mm256_set1_epi32(i0));
        // (0 <= di <= 7 checked both ways: a set whose rows do not ascend takes the gathers.)
        const __m256i outside = _mm256_or_si256(_mm256_cmpgt_epi32(di, _mm256_set1_epi32(7)),
                                                _mm256_cmpgt_epi32(_mm256_setzero_si256(), di));
        if (i0 + 8 <= in.n && _mm256_movemask_epi8(outside) == 0) {
            const double* base = r + 3 * static_cast<long>(i0);
            const __m512d a0 = _mm512_loadu_pd(base), a1 = _mm512_loadu_pd(base + 8),
                          a2 = _mm512_loadu_pd(base + 16);
            const __m512i f0 = _mm512_maskz_cvtepi32_epi64(0xFF, _mm256_mullo_epi32(di, three));
            auto pick = [&](__m512i f) { // flat index f < 24: from (a0, a1) below 16, else a2
                const __mmask8 hi = _mm512_cmp_epi64_mask(f, _mm512_set1_epi64(15), _MM_CMPINT_NLE);
                return _mm512_mask_permutexvar_pd(_mm512_permutex2var_pd(a0, f, a1), hi, f, a2);
            };
            rix = pick(f0);
            riy = pick(_mm512_add_epi64(f0, _mm512_set1_epi64(1)));
            riz = pick(_mm512_add_epi64(f0, _mm512_set1_epi64(2)));
        } else {
            rix = gather(i3, r);
            riy = gather(i3, r + 1);
            riz = gather(i3, r + 2);
        }
        __m512d ddx = _mm512_sub_pd(gather(j3, r), rix);
        __m512d ddy = _mm512_sub_pd(gather(j3, r + 1), riy);
        __m512d ddz = _mm512_sub_pd(gather(j3, r + 2), riz);
        ddx = wrap(ddx, hx, mhx, Lx);
        ddy = wrap(ddy, hy, mhy, Ly);
        ddz = wrap(ddz, hz, mhz, Lz);
        // squaredNorm: (x x + y y) + z z; contact distance R_i + R_j.
        const __m512d d2 =
            _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(ddx, ddx), _mm512_mul_pd(ddy, ddy)),
                          _mm512_mul_pd(ddz, ddz));
        // Equal spheres skip two gathers: R + R is the same sum.
        const __m512d c = in.contact_mono > 0.0 ? _mm512_set1_pd(in.contact_mono)
                                                : _mm512_add_pd(gather(iv, in.R), gather(jv, in.R));
        const __mmask8 close = _mm512_cmp_pd_mask(d2, _mm512_mul_pd(c, c), _CMP_LT_OQ);
        const __m512i act8 = _mm512_maskz_cvtepu8_epi32(
            0xFFFF, _mm_loadl_epi64(reinterpret_cast<const __m128i*>(ap)));
        const __mmask8 active = static_cast<__mmask8>(_mm512_test_epi32_mask(act8, act8) & valid);
        const __mmask8 touching =
            static_cast<__mmask8>(close & (in.allow_new ? valid : active) & valid);
        __mmask8 open = static_cast<__mmask8>(active & ~touching);
        while (open) { // rare: a contact opened
            opened[nop++] = k + __builtin_ctz(open);
            open = static_cast<__mmask8>(open & (open - 1));
        }
        // Compress in registers and store only the touching lanes (a masked store; the
        // memory form of compress is slow on some CPUs).
        const __mmask16 first = static_cast<__mmask16>((1u << __builtin_popcount(touching)) - 1u);
        const __m512i kv = _mm512_add_epi32(_mm512_set1_epi32(k), lane);
        const __m512i iw = _mm512_maskz_loadu_epi32(0x00FF, ip);
        _mm512_mask_storeu_epi32(out_k + m, first, _mm512_maskz_compress_epi32(touching, kv));
        _mm512_mask_storeu_epi32(out_i + m, first, _mm512_maskz_compress_epi32(touching, iw));
        const __mmask8 first8 = static_cast<__mmask8>(first);
        _mm512_mask_storeu_pd(dx + m, first8, _mm512_maskz_compress_pd(touching, ddx));
        _mm512_mask_storeu_pd(dy + m, first8, _mm512_maskz_compress_pd(touching, ddy));
        _mm512_mask_storeu_pd(dz + m, first8, _mm512_maskz_compress_pd(touching, ddz));
        m += __builtin_popcount(touching);
    };
    int k = k0;
    for (; k + 8 <= k1; k += 8)
        block(in.nbr + k, in.row + k, in.active + k, k, 0xFF);
    if (k < k1) { // the last partial vector, from padded copies (lanes past k1 use sphere 0)
        int jp[8] = {}, ip[8] = {};
        unsigned char ap[8] = {};
        for (int b = 0; b < k1 - k; ++b) {
            jp[b] = in.nbr[k + b];
            ip[b] = in.row[k + b];
            ap[b] = in.active[k + b];
        }
        block(jp, ip, ap, k, static_cast<__mmask8>((1u << (k1 - k)) - 1u));
    }
    *n_opened = nop;
    return m;
}

} // namespace granpack::md::touching_detail
#endif
