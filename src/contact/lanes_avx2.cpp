// The lane kernel, 4 contacts per instruction. Compiled with -mavx2 -ffp-contract=off (no fused
// multiply-adds): see lanes_isa.hpp for why it includes nothing else.
#include "contact/lanes_isa.hpp"

#if defined(__x86_64__)
#include <immintrin.h>

namespace granpack::contact::lanes_detail {
namespace {
constexpr int W = 4;
typedef double V __attribute__((vector_size(32)));
[[gnu::always_inline]] inline V vsqrt(V x) {
    return reinterpret_cast<V>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(x)));
}
#include "contact/lanes_kernel.inc"
} // namespace

void run_avx2(const LawConstants& c, double* base, unsigned long stride, int count) {
    run_kernel(c, base, stride, count);
}

} // namespace granpack::contact::lanes_detail
#endif
