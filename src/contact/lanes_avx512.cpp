// The lane kernel, 8 contacts per instruction. Compiled with -mavx512f -ffp-contract=off (no fused
// multiply-adds): see lanes_isa.hpp for why it includes nothing else.
#include "contact/lanes_isa.hpp"

#if defined(__x86_64__)
#include <immintrin.h>

namespace granpack::contact::lanes_detail {
namespace {
constexpr int W = 8;
typedef double V __attribute__((vector_size(64)));
// Zero-masked with every lane selected: the same vsqrtpd as _mm512_sqrt_pd, whose undefined
// pass-through operand trips GCC 12's -Wmaybe-uninitialized (an error under -Werror).
[[gnu::always_inline]] inline V vsqrt(V x) {
    return reinterpret_cast<V>(_mm512_maskz_sqrt_pd(0xFF, reinterpret_cast<__m512d>(x)));
}
#include "contact/lanes_kernel.inc"
} // namespace

void run_avx512(const LawConstants& c, double* base, unsigned long stride, int count) {
    run_kernel(c, base, stride, count);
}

} // namespace granpack::contact::lanes_detail
#endif
