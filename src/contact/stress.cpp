#include "contact/stress.hpp"

namespace granpack::contact {

Stress make_stress(const Eigen::Matrix3d& mvv_sum, const Eigen::Matrix3d& virial_sum,
                   double volume) {
    Stress s;
    s.kinetic = mvv_sum / volume;
    s.contact = virial_sum / volume;
    return s;
}

Eigen::Matrix3d kinetic_sum(const Packing& p) {
    Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < p.size(); ++i)
        k += p.mass(i) * p.v[i] * p.v[i].transpose();
    return k;
}

Eigen::Matrix3d elastic_virial_sum(const Packing& p) {
    Eigen::Matrix3d w = Eigen::Matrix3d::Zero();
    for (const auto& c : p.contacts) {
        const Vec3 d = p.cell.branch(p.r[c.i], p.r[c.j]);
        const Vec3 n = d.normalized();
        w += (c.N * n + c.T) * d.transpose();
    }
    return w;
}

Stress stress(const Packing& p) {
    return make_stress(kinetic_sum(p), elastic_virial_sum(p), p.cell.volume());
}

} // namespace granpack::contact
