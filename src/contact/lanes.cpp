#include "contact/lanes.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace granpack::contact {

void Lanes::reserve(std::size_t n) {
    const std::size_t stride = (n + 7) / 8 * 8;
    if (stride <= stride_) return;
    stride_ = stride;
    data_.assign(static_cast<std::size_t>(Col::count) * stride_, 0.0);
}

const char* isa_name(Isa isa) {
    switch (isa) {
    case Isa::avx2:
        return "avx2";
    case Isa::avx512:
        return "avx512";
    default:
        return "scalar";
    }
}

bool cpu_has(Isa isa) {
#if !defined(__x86_64__)
    return isa == Isa::scalar;
#endif
    switch (isa) {
    case Isa::avx2:
        return __builtin_cpu_supports("avx2");
    case Isa::avx512:
        return __builtin_cpu_supports("avx512f");
    default:
        return true;
    }
}

Isa kernel_isa() {
    static const Isa chosen = [] {
        const char* env = std::getenv("GRANPACK_KERNEL");
        if (env == nullptr || *env == '\0')
            return cpu_has(Isa::avx512) ? Isa::avx512
                   : cpu_has(Isa::avx2) ? Isa::avx2
                                        : Isa::scalar;
        for (Isa isa : {Isa::scalar, Isa::avx2, Isa::avx512})
            if (std::string(env) == isa_name(isa)) {
                if (!cpu_has(isa))
                    throw std::invalid_argument(std::string("GRANPACK_KERNEL=") + env +
                                                ": this CPU does not support it");
                return isa;
            }
        throw std::invalid_argument(std::string("GRANPACK_KERNEL=") + env +
                                    ": expected scalar, avx2 or avx512");
    }();
    return chosen;
}

namespace {

/// The reference itself, one contact at a time: the fallback, and what the tests compare with.
void run_scalar(const Law& law, double dt, Lanes& lanes, int count) {
    auto c = [&](Col f) { return lanes.col(f); };
    auto v3 = [&](Col f, int m) {
        const double* p = c(f);
        const std::size_t s = lanes.stride();
        return Vec3(p[m], p[s + m], p[2 * s + m]);
    };
    auto put = [&](Col f, int m, const Vec3& x) {
        double* p = c(f);
        const std::size_t s = lanes.stride();
        p[m] = x[0], p[s + m] = x[1], p[2 * s + m] = x[2];
    };
    for (int m = 0; m < count; ++m) {
        const Vec3 d = v3(Col::dx, m);
        const double Ri = c(Col::Ri)[m], Rj = c(Col::Rj)[m];
        const Geometry g = geometry(law, d, Ri + Rj, c(Col::meff)[m], c(Col::sqrt_Rstar)[m]);
        const PairState ps{d, v3(Col::vx, m), v3(Col::wix, m), v3(Col::wjx, m), Ri, Rj, 0.0, 0.0};
        History hist{v3(Col::Tx, m), v3(Col::nx, m), c(Col::h)[m], c(Col::sqrt_h)[m]};
        const Force f = evaluate_touching(law, ps, g, dt, hist);
        put(Col::Tx, m, hist.T);
        put(Col::nx, m, hist.n);
        c(Col::h)[m] = hist.h;
        c(Col::sqrt_h)[m] = hist.sqrt_h;
        put(Col::Fx, m, f.F);
        put(Col::Qix, m, f.torque_i);
        put(Col::Qjx, m, f.torque_j);
    }
}

} // namespace

void evaluate_lanes(Isa isa, const Law& law, double dt, Lanes& lanes, int count) {
    if (static_cast<std::size_t>(count) > lanes.capacity())
        throw std::invalid_argument("evaluate_lanes: more contacts than the lanes hold");
    const lanes_detail::LawConstants k{
        law.Et,       law.kt_ratio,          law.mu,     law.zeta,     dt,
        law.mu > 0.0, std::isfinite(law.mu), law.walton, law.rotate_T, law.coulomb_total};
    switch (isa) {
    case Isa::avx2:
        lanes_detail::run_avx2(k, lanes.data(), lanes.stride(), count);
        break;
    case Isa::avx512:
        lanes_detail::run_avx512(k, lanes.data(), lanes.stride(), count);
        break;
    default:
        run_scalar(law, dt, lanes, count);
    }
}

} // namespace granpack::contact
