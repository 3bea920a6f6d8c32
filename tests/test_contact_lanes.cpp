// The lane kernels of contact/lanes.hpp (AVX2, AVX-512 and the scalar fallback) against the
// reference law contact::evaluate, contact by contact and bit for bit: forces, torques and the
// new history. Geometries: random (polydisperse, any orientation, loading and unloading,
// rotating normals), sliding and sticking, new contacts (h = 0), frozen pairs (no motion since
// the last step), a normal that flipped (the antiparallel branch of rotate_between), deflection
// changes at the Walton threshold; mu = 0, finite and infinite; batch sizes that leave partial
// vectors.
#include "contact/hertz_mindlin.hpp"
#include "contact/lanes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

using namespace granpack;
using namespace granpack::contact;

namespace {

struct Case {
    PairState s;
    History h;
};

bool same_bits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

/// A random tangent-ish vector of magnitude up to `scale` (not exactly tangent: the law
/// projects).
Vec3 random_vec(std::mt19937_64& g, double scale) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    return scale * Vec3(u(g), u(g), u(g));
}

std::vector<Case> make_cases(std::mt19937_64& g, int count) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Case> cases;
    for (int c = 0; c < count; ++c) {
        Case k;
        const int kind = c % 8;
        k.s.Ri = kind == 0 ? 0.5 : 0.3 + 0.7 * u(g);
        k.s.Rj = kind == 0 ? 0.5 : 0.3 + 0.7 * u(g);
        const double sum = k.s.Ri + k.s.Rj;
        const Vec3 dir = random_vec(g, 1.0).normalized();
        const double gap = sum * (kind == 1 ? 1e-3 * u(g) : 0.05 * u(g)); // overlap
        k.s.d = (sum - gap) * dir;
        if (k.s.d.squaredNorm() >= sum * sum) k.s.d *= 0.999;
        const double mi = k.s.Ri * k.s.Ri * k.s.Ri, mj = k.s.Rj * k.s.Rj * k.s.Rj;
        k.s.meff = mi * mj / (mi + mj);
        k.s.sqrt_Rstar = std::sqrt(k.s.Ri * k.s.Rj / sum);
        k.s.vrel = random_vec(g, kind == 2 ? 10.0 : 0.1);
        k.s.omega_i = random_vec(g, 0.1);
        k.s.omega_j = random_vec(g, 0.1);
        const double h = sum - std::sqrt(k.s.d.squaredNorm());
        const Vec3 n = k.s.d / std::sqrt(k.s.d.squaredNorm());
        switch (kind) {
        case 3: // new contact: empty history
            break;
        case 4: // frozen pair: nothing moved since the last evaluation
            k.s.vrel.setZero();
            k.s.omega_i.setZero();
            k.s.omega_j.setZero();
            k.h = History{random_vec(g, 1e-3), n, h, std::sqrt(h)};
            break;
        case 5: // the normal flipped: rotate_between's antiparallel branch
            k.h = History{random_vec(g, 1e-3), -n, h * 1.01, std::sqrt(h * 1.01)};
            break;
        case 6: { // deflection change at the Walton threshold (4 eps (R_i + R_j))
            const double eps = std::numeric_limits<double>::epsilon();
            const double h0 = h + (u(g) < 0.5 ? 4.0 : 5.0) * eps * sum;
            k.h = History{random_vec(g, 1e-3), n, h0, std::sqrt(h0)};
            break;
        }
        default: { // a loaded contact whose normal turned a little, loading or unloading
            const Vec3 n0 = (n + random_vec(g, 1e-3)).normalized();
            const double h0 = h * (0.9 + 0.2 * u(g));
            // kind 2 and 7: large T, beyond any Coulomb cone (sliding)
            const double scale = kind == 2 || kind == 7 ? 10.0 : 1e-4;
            k.h = History{random_vec(g, scale), n0, h0, std::sqrt(h0)};
        }
        }
        cases.push_back(k);
    }
    return cases;
}

void load(Lanes& ln, const std::vector<Case>& cases) {
    ln.reserve(cases.size());
    const std::size_t s = ln.stride();
    auto put = [&](Col f, std::size_t m, const Vec3& x) {
        double* p = ln.col(f);
        p[m] = x[0], p[s + m] = x[1], p[2 * s + m] = x[2];
    };
    for (std::size_t m = 0; m < cases.size(); ++m) {
        const Case& c = cases[m];
        put(Col::dx, m, c.s.d);
        put(Col::vx, m, c.s.vrel);
        put(Col::wix, m, c.s.omega_i);
        put(Col::wjx, m, c.s.omega_j);
        ln.col(Col::Ri)[m] = c.s.Ri;
        ln.col(Col::Rj)[m] = c.s.Rj;
        ln.col(Col::meff)[m] = c.s.meff;
        ln.col(Col::sqrt_Rstar)[m] = c.s.sqrt_Rstar;
        put(Col::Tx, m, c.h.T);
        put(Col::nx, m, c.h.n);
        ln.col(Col::h)[m] = c.h.h;
        ln.col(Col::sqrt_h)[m] = c.h.sqrt_h;
    }
}

/// Number of (contact, component) values whose bits differ from the reference's; counts the
/// sliding contacts and the Walton rescalings on the way, so the test knows it covered them.
struct Comparison {
    int differing = 0, sliding = 0, unloading = 0, first_bad = -1;
};

Comparison compare(Isa isa, const Law& law, double dt, const std::vector<Case>& cases) {
    Lanes ln;
    load(ln, cases);
    evaluate_lanes(isa, law, dt, ln, static_cast<int>(cases.size()));
    const std::size_t s = ln.stride();
    Comparison out;
    for (std::size_t m = 0; m < cases.size(); ++m) {
        History h = cases[m].h;
        const Force f = evaluate(law, cases[m].s, dt, h);
        EXPECT_TRUE(f.touching);
        const double eps = std::numeric_limits<double>::epsilon();
        out.unloading +=
            cases[m].h.h > 0.0 && cases[m].h.h - h.h > 4.0 * eps * (cases[m].s.Ri + cases[m].s.Rj);
        out.sliding += std::isfinite(law.mu) && law.mu > 0.0 &&
                       h.T.norm() >= law.mu * f.N_elastic * (1.0 - 1e-12);
        const Vec3 ref[] = {f.F, f.torque_i, f.torque_j, h.T, h.n};
        const Col cols[] = {Col::Fx, Col::Qix, Col::Qjx, Col::Tx, Col::nx};
        // Without friction the force is the kernels' only output (lanes.hpp).
        const bool all = law.mu > 0.0;
        int bad = 0;
        for (int q = 0; q < (all ? 5 : 1); ++q)
            for (int a = 0; a < 3; ++a)
                bad += !same_bits(ln.col(cols[q])[a * s + m], ref[q][a]);
        if (all) {
            bad += !same_bits(ln.col(Col::h)[m], h.h);
            bad += !same_bits(ln.col(Col::sqrt_h)[m], h.sqrt_h);
        }
        if (bad && out.first_bad < 0) out.first_bad = static_cast<int>(m);
        out.differing += bad;
    }
    return out;
}

Law law_with(double mu) {
    Material mat;
    mat.kappa = 39000.0;
    mat.nu = 0.3;
    mat.mu = mu;
    mat.zeta = 0.98;
    return Law::from(mat);
}

} // namespace

TEST(ContactLanes, EveryKernelGivesTheReferenceBits) {
    std::mt19937_64 g(20261215);
    const double dt = 2.5e-4;
    int tested = 0;
    for (Isa isa : {Isa::scalar, Isa::avx2, Isa::avx512}) {
        if (!cpu_has(isa)) continue;
        ++tested;
        for (double mu : {0.0, 0.3, std::numeric_limits<double>::infinity()})
            for (int count : {1, 5, 8, 13, 4003}) { // partial vectors at the end of a batch
                const std::vector<Case> cases = make_cases(g, count);
                const Comparison c = compare(isa, law_with(mu), dt, cases);
                EXPECT_EQ(c.differing, 0) << isa_name(isa) << " mu " << mu << " count " << count
                                          << ": first differing contact " << c.first_bad;
                if (count == 4003) {
                    EXPECT_GT(c.unloading, 100) << "the Walton rescaling must be exercised";
                    if (mu == 0.3) {
                        EXPECT_GT(c.sliding, 100) << "sliding must be exercised";
                    }
                }
            }
    }
    EXPECT_GE(tested, 1);
}

TEST(ContactLanes, TheTangentialLawVariantsGiveTheReferenceBits) {
    // Each variant of the tangential law (Material: walton, rotate_T, coulomb_total) alone,
    // at finite and infinite friction: the kernels follow the reference there too.
    std::mt19937_64 g(20261221);
    const double dt = 2.5e-4;
    for (Isa isa : {Isa::scalar, Isa::avx2, Isa::avx512}) {
        if (!cpu_has(isa)) continue;
        for (int variant = 0; variant < 3; ++variant)
            for (double mu : {0.3, std::numeric_limits<double>::infinity()}) {
                Law law = law_with(mu);
                law.walton = variant != 0;
                law.rotate_T = variant != 1;
                law.coulomb_total = variant == 2;
                const std::vector<Case> cases = make_cases(g, 1003);
                const Comparison c = compare(isa, law, dt, cases);
                EXPECT_EQ(c.differing, 0) << isa_name(isa) << " variant " << variant << " mu " << mu
                                          << ": first differing contact " << c.first_bad;
            }
    }
}

TEST(ContactLanes, TheRunTimeChoiceIsSupported) {
    EXPECT_TRUE(cpu_has(kernel_isa()));
}

TEST(ContactLanes, TooManyContactsAreRefused) {
    Lanes ln;
    ln.reserve(3);
    EXPECT_THROW(evaluate_lanes(Isa::scalar, law_with(0.3), 1e-4, ln, 9), std::invalid_argument);
}
