#include "geometry/renumber.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>

namespace granpack {

std::vector<int> spatial_order(const Packing& p) {
    const int n = static_cast<int>(p.size());
    const double d = 2.0 * p.max_radius();
    int m[3];
    for (int a = 0; a < 3; ++a) { // at most 2^20 bins a side: far above any packing
        const double bins = d > 0.0 ? p.cell.L[a] / d : 1.0;
        m[a] = static_cast<int>(std::clamp(std::isfinite(bins) ? bins : 1.0, 1.0, 1048576.0));
    }
    std::vector<std::uint64_t> key(n);
    for (int i = 0; i < n; ++i) {
        std::uint64_t k = 0;
        for (int a = 2; a >= 0; --a) {
            double s = p.r[i][a] / p.cell.L[a];
            s -= std::floor(s); // scaled coordinate in [0, 1) (stored positions may lie outside)
            const int b = std::clamp(static_cast<int>(s * m[a]), 0, m[a] - 1);
            k = (k << 21) | static_cast<std::uint64_t>(b);
        }
        key[i] = k;
    }
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return key[x] < key[y]; });
    return order;
}

std::vector<std::int64_t> sphere_ids(const Packing& p) {
    if (!p.id.empty()) return p.id;
    std::vector<std::int64_t> id(p.size());
    std::iota(id.begin(), id.end(), std::int64_t{1});
    return id;
}

void renumber(Packing& p, const std::vector<int>& order) {
    const std::size_t n = p.size();
    if (order.size() != n)
        throw std::invalid_argument("renumber: an order of " + std::to_string(order.size()) +
                                    " spheres for a packing of " + std::to_string(n));
    std::vector<int> inv(n, -1);
    for (std::size_t k = 0; k < n; ++k) {
        const int o = order[k];
        if (o < 0 || static_cast<std::size_t>(o) >= n || inv[o] >= 0)
            throw std::invalid_argument("renumber: the order is not a permutation of 0..n-1");
        inv[o] = static_cast<int>(k);
    }
    for (const ContactState& c : p.contacts) // before anything changes
        if (c.i < 0 || c.j < 0 || static_cast<std::size_t>(c.i) >= n ||
            static_cast<std::size_t>(c.j) >= n)
            throw std::invalid_argument("renumber: a contact names a sphere out of range");
    std::vector<std::int64_t> id = sphere_ids(p);
    auto permute = [&](auto& a) {
        if (a.size() != n) return; // checked by whoever reads or writes the packing
        auto old = a;
        for (std::size_t k = 0; k < n; ++k)
            a[k] = old[order[k]];
    };
    permute(p.r);
    permute(p.v);
    permute(p.omega);
    permute(p.R);
    permute(id);
    p.id = std::move(id);
    for (ContactState& c : p.contacts) {
        c.i = inv[c.i];
        c.j = inv[c.j];
        if (c.i > c.j) { // stored with i < j: the force of the new i on the new j, its normal
            std::swap(c.i, c.j);
            c.T = -c.T;
            c.n = -c.n;
        }
    }
    std::sort(p.contacts.begin(), p.contacts.end(),
              [](const ContactState& a, const ContactState& b) {
                  return a.i != b.i ? a.i < b.i : a.j < b.j;
              });
}

void renumber_by_id(Packing& p) {
    if (p.id.empty()) return;
    if (!std::is_sorted(p.id.begin(), p.id.end())) {
        std::vector<int> order(p.size());
        std::iota(order.begin(), order.end(), 0);
        std::sort(order.begin(), order.end(), [&](int a, int b) { return p.id[a] < p.id[b]; });
        renumber(p, order);
    }
    for (std::size_t k = 0; k < p.id.size(); ++k)
        if (p.id[k] != static_cast<std::int64_t>(k) + 1) return;
    p.id.clear();
}

} // namespace granpack
