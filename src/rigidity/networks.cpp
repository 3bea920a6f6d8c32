// rigidity/ owns the statics of the contact network (MODEL.md section 7): rigidity matrix, ranks,
// mechanisms, stiffness and stability. It may call geometry/, contact/ and analysis/backbone.
#include "rigidity/networks.hpp"

#include "contact/hertz_mindlin.hpp"
#include "contact/overlaps.hpp"
#include "rigidity/framework.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace granpack::rigidity {

Packing fcc_network(int k, double overlap, double jitter, double keep_fraction, double mu,
                    double kappa, std::uint64_t seed) {
    Packing p;
    p.material.kappa = kappa;
    p.material.mu = mu;
    const double b = std::sqrt(2.0) * (1.0 - overlap); // cubic edge: nn distance b / sqrt 2
    p.cell.L = Vec3::Constant(k * b);
    const Vec3 basis[4] = {{0.0, 0.0, 0.0}, {0.5, 0.5, 0.0}, {0.5, 0.0, 0.5}, {0.0, 0.5, 0.5}};
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    for (int x = 0; x < k; ++x)
        for (int y = 0; y < k; ++y)
            for (int z = 0; z < k; ++z)
                for (const auto& e : basis) {
                    const Vec3 shake(uni(rng), uni(rng), uni(rng));
                    p.r.push_back(p.cell.wrap((Vec3(x, y, z) + e) * b + jitter * shake));
                }
    const std::size_t n = p.r.size();
    p.R.assign(n, 0.5);
    p.v.assign(n, Vec3::Zero());
    p.omega.assign(n, Vec3::Zero());
    contact::contacts_from_overlaps(p);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    std::vector<ContactState> kept;
    for (auto& c : p.contacts) {
        if (u01(rng) >= keep_fraction) continue;
        if (mu > 0.0) {
            Vec3 t1, t2;
            tangent_basis(contact_geometry(p, c).n, t1, t2);
            const double phi = 2.0 * M_PI * u01(rng);
            c.T = 0.5 * std::min(mu, 1.0) * c.N * u01(rng) *
                  (std::cos(phi) * t1 + std::sin(phi) * t2);
        }
        kept.push_back(c);
    }
    p.contacts = std::move(kept);
    p.seed = seed;
    p.recipe = "rigidity::fcc_network k=" + std::to_string(k) +
               " overlap=" + std::to_string(overlap) + " jitter=" + std::to_string(jitter) +
               " keep=" + std::to_string(keep_fraction);
    return p;
}

} // namespace granpack::rigidity
