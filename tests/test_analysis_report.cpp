// Tests of analysis/ JSON report: documented keys present with physically checked values
// (compressed fcc: every quantity known in closed form), and aggregation over samples.
#include "analysis/report.hpp"

#include "contact/hertz_mindlin.hpp"
#include "contact/overlaps.hpp"
#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace granpack;
using namespace granpack::analysis;

TEST(Report, CompressedFccKeysAndValues) {
    const double h = 1e-3;
    const Packing p = test::compressed_fcc(4, h);
    Options opt;
    opt.fit_h_max = 0.3;
    const nlohmann::json j = analyze(p, opt);
    EXPECT_EQ(j["n"], 256);
    EXPECT_NEAR(j["phi"].get<double>(), M_PI / (3.0 * std::sqrt(2.0)) / std::pow(1 - h, 3), 1e-12);
    EXPECT_DOUBLE_EQ(j["z"].get<double>(), 12.0);
    EXPECT_DOUBLE_EQ(j["z_star"].get<double>(), 12.0);
    EXPECT_DOUBLE_EQ(j["x0"].get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(j["coordination"]["x_i"][12].get<double>(), 1.0);
    // Virial: P = (1/3V) sum N r; z Phi <N> / pi assumes r = a, so the ratio is 1/(1 - h).
    const double N = contact::Law::from(p.material).normal_force(h, 0.25);
    const double P = 6.0 * 256 * N * (1 - h) / (3.0 * p.cell.volume());
    EXPECT_NEAR(j["pressure"].get<double>(), P, 1e-12 * P);
    EXPECT_NEAR(j["forces"]["pressure_check"].get<double>(), h / (1 - h), 1e-12);
    EXPECT_NEAR(j["forces"]["Z_2"].get<double>(), 1.0, 1e-12); // all forces equal
    EXPECT_NEAR(j["forces"]["Z_5_3"].get<double>(), 1.0, 1e-12);
    EXPECT_NEAR(j["forces"]["mean_N"].get<double>(), N, 1e-12 * N);
    EXPECT_EQ(j["forces"]["two"]["n_contacts"], 0);
    // Bond order under the documented keys, <dc> written like 1.4.
    for (const char* dc : {"1.1", "1.2", "1.3", "1.35", "1.4"}) {
        ASSERT_TRUE(j["order"].contains(dc)) << dc;
        EXPECT_NEAR(j["order"][dc]["Q6_local_mean"].get<double>(), 0.574524, 1e-6);
        EXPECT_NEAR(j["order"][dc]["Q4_local_mean"].get<double>(), 0.190941, 1e-6);
        EXPECT_NEAR(j["order"][dc]["Q6_global"].get<double>(), 0.574524, 1e-6);
        EXPECT_DOUBLE_EQ(j["order"][dc]["x_cr"].get<double>(), 1.0);
    }
    EXPECT_DOUBLE_EQ(j["order"]["1.4"]["fractions"]["fcc"].get<double>(), 1.0);
    // z(h): the 12 contacts at every h, the next shell (gap sqrt(2)(1-h) - 1 = 0.413) beyond.
    const auto& z = j["z_h"]["I"]["z"];
    EXPECT_DOUBLE_EQ(z[0].get<double>(), 12.0);
    EXPECT_DOUBLE_EQ(z[z.size() - 1].get<double>(), 18.0);
    EXPECT_EQ(j["motifs"]["tetrahedra"], 2 * 256);
    EXPECT_EQ(j["motifs"]["face_sharing_tetrahedron_pairs"], 0);
    EXPECT_EQ(j["divalent"]["count"], 0);
    EXPECT_TRUE(j["frictionless_guard_ok"].get<bool>());
    // g(r): a delta peak at 1 - h holding 12 neighbours per sphere.
    const auto& g = j["pair_correlation"]["I"];
    const double rho = 256 / p.cell.volume();
    double neighbours = 0.0;
    for (std::size_t k = 0; k < g["r"].size(); ++k) {
        const double r = g["r"][k].get<double>();
        if (r < 1.2)
            neighbours += g["g"][k].get<double>() * rho * (255.0 / 256.0) * 4.0 * M_PI * r * r *
                          g["dr"].get<double>();
    }
    EXPECT_NEAR(neighbours, 12.0, 0.05); // shell volume vs 4 pi r^2 dr at r = 0.99 +- 0.01
}

TEST(Report, ImportedPackingHasNoFrictionMobilisation) {
    Options opt;
    opt.tangential_forces_known = false;
    opt.curves = false;
    const nlohmann::json j = analyze(test::compressed_fcc(3, 1e-3), opt);
    EXPECT_TRUE(j["forces"]["M_1"].is_null());
    EXPECT_FALSE(j["forces"]["tangential_known"].get<bool>());
    EXPECT_FALSE(j.contains("pair_correlation"));
}

TEST(Report, AggregationMeanAndSampleStd) {
    Options opt;
    opt.dc = {1.2};
    std::vector<Packing> ps{test::compressed_fcc(3, 1e-3), test::compressed_fcc(3, 2e-3),
                            test::compressed_fcc(3, 4e-3)};
    const nlohmann::json all = analyze(ps, opt);
    EXPECT_EQ(all["n_samples"], 3);
    ASSERT_EQ(all["samples"].size(), 3u);
    double m = 0.0, s = 0.0;
    for (const auto& r : all["samples"])
        m += r["pressure"].get<double>() / 3.0;
    for (const auto& r : all["samples"])
        s += std::pow(r["pressure"].get<double>() - m, 2) / 2.0;
    EXPECT_NEAR(all["mean"]["pressure"].get<double>(), m, 1e-12 * m);
    EXPECT_NEAR(all["std"]["pressure"].get<double>(), std::sqrt(s), 1e-9 * std::sqrt(s));
    EXPECT_DOUBLE_EQ(all["mean"]["order"]["1.2"]["x_cr"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(all["std"]["z"].get<double>(), 0.0);
    // Arrays of equal length are averaged element by element.
    EXPECT_EQ(all["mean"]["forces"]["P_f"]["P"].size(), 50u);
}

TEST(Report, SmallestCellIsAnalysedWithTheCutOffsThatFit) {
    // n = 32 (the smallest `prepare` accepts), neighbours at 0.98 a: L = 2 sqrt(2) 0.98 a, so
    // only bonds shorter than L / 2 = 1.386 a are meaningful; longer cut-offs are omitted and
    // said, the rest analysed (the gap curve stops at L / 2 too) instead of failing the report.
    const Packing p = test::compressed_fcc(2, 0.02);
    const nlohmann::json r = analysis::analyze(p, analysis::Options{});
    EXPECT_TRUE(r["order"].contains("1.35"));
    EXPECT_FALSE(r["order"].contains("1.4"));
    EXPECT_TRUE(r["order_omitted"].contains("1.4"));
    EXPECT_NEAR(r["order"]["1.1"]["Z"].get<double>(), 12.0, 1e-12) << "fcc: 12 bonds each";
}

TEST(Report, SameReportForAnyThreadCount) {
    // A disordered 50:50 mixture (radii 0.42 and 0.58, 2000 spheres at random, Phi ~ 0.5, many
    // overlaps and so contacts with Hertz forces): every number of the report, g(r) with its
    // partials, z(h) and the bond order of every cut-off included, the same bits on 1, 2 and 3
    // threads (the pair rows, histograms and harmonics run on the threads).
    Packing p;
    const int n = 2000;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < n; ++i)
        p.R.push_back(i % 2 ? 0.58 : 0.42);
    double vs = 0.0;
    for (double R : p.R)
        vs += 4.0 / 3.0 * M_PI * R * R * R;
    p.cell.L = Vec3(1.0, 1.1, 0.9) * std::cbrt(vs / 0.5 / 0.99);
    for (int i = 0; i < n; ++i)
        p.r.push_back(Vec3(u(rng), u(rng), u(rng)).cwiseProduct(p.cell.L));
    p.v.assign(n, Vec3::Zero());
    p.omega.assign(n, Vec3::Zero());
    contact::contacts_from_overlaps(p);
    ASSERT_GT(p.contacts.size(), 1000u);
    Options opt;
    opt.curves = true;
    std::string first;
    for (int t : {1, 2, 3}) {
        opt.threads = t;
        const std::string got = analyze(p, opt).dump();
        if (t == 1) {
            first = got;
            EXPECT_NE(got.find("\"partials\""), std::string::npos);
        } else {
            EXPECT_EQ(got, first) << t << " threads";
        }
    }
}
