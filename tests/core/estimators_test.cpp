// Empirical lateral-spread estimators (issue 12 §4) and the residual-strength yield stress
// (issue 12 §5). Youd et al. 2002 is held to the paper's own case-history table (the 484
// vectors it was fitted to) and its stated scatter; where no published table was at hand
// offline, the expected number is the paper's equation evaluated by hand, term by term, in
// the comment beside it, and the properties the papers state (how D scales with H, theta,
// T15) are checked as such.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <numbers>

#include "core/estimators/lateral_spread.hpp"
#include "core/rheology/residual_strength.hpp"
#include "core/rheology/rheology.hpp"
#include "core/rheology/yield_stress.hpp"
#include "core/studies/analytic_references.hpp"

using namespace liqsph;
using namespace liqsph::estimators;

namespace {

TEST(Hamada1986, ThesisEquation1_1) {
  // D = 0.75 sqrt(H) cbrt(theta): H = 5 m, theta = 1 %: 0.75 * 2.2360680 = 1.6770510 m
  EXPECT_NEAR(hamada_1986(5.0, 1.0), 1.6770510, 1e-7);
  // the EFM-3 model (Table 4.1: H = 0.25 m, theta = 4.2 %): 0.75 * 0.5 * 1.6134286 = 0.6050357 m
  EXPECT_NEAR(hamada_1986(0.25, 4.2), 0.6050357, 1e-7);
  // four times the thickness doubles D; eight times the slope doubles it too
  EXPECT_NEAR(hamada_1986(8.0, 3.0) / hamada_1986(2.0, 3.0), 2.0, 1e-12);
  EXPECT_NEAR(hamada_1986(2.0, 16.0) / hamada_1986(2.0, 2.0), 2.0, 1e-12);
}

TEST(Youd2002, GroundSlopeAndFreeFaceEquations) {
  // R0 = 10^(0.89 M - 5.64): M = 7.5 -> 10^1.035 = 10.839269 km
  EXPECT_NEAR(youd_2002_distance_saturation(7.5), 10.839269, 1e-6);
  // ground slope, M 7.5, R 10 km, S 1 %, T15 5 m, F15 10 %, D50_15 0.3 mm:
  //   -16.213 + 1.532*7.5 (11.49) - 1.406 log(20.839269) (-1.854350) - 0.012*10 (-0.12)
  //   + 0.338 log 1 (0) + 0.540 log 5 (0.377444) + 3.413 log 90 (6.669830)
  //   - 0.795 log 0.4 (+0.316362) = 0.666286 -> DH = 4.637533 m
  EXPECT_NEAR(youd_2002_ground_slope(7.5, 10, 1.0, 5, 10, 0.3), 4.637533, 1e-6);
  // free face, M 7.0, R 20 km, W 10 %, T15 3 m, F15 20 %, D50_15 0.2 mm: DH = 0.392461 m
  EXPECT_NEAR(youd_2002_free_face(7.0, 20, 10.0, 3, 20, 0.2), 0.392461, 1e-6);
  // log-linear in each input: twice T15 multiplies DH by 2^0.540, twice S by 2^0.338,
  // twice W by 2^0.592
  EXPECT_NEAR(youd_2002_ground_slope(7.5, 10, 1.0, 10, 10, 0.3) / youd_2002_ground_slope(7.5, 10, 1.0, 5, 10, 0.3),
              std::pow(2.0, 0.540), 1e-12);
  EXPECT_NEAR(youd_2002_ground_slope(7.5, 10, 2.0, 5, 10, 0.3) / youd_2002_ground_slope(7.5, 10, 1.0, 5, 10, 0.3),
              std::pow(2.0, 0.338), 1e-12);
  EXPECT_NEAR(youd_2002_free_face(7.0, 20, 20.0, 3, 20, 0.2) / youd_2002_free_face(7.0, 20, 10.0, 3, 20, 0.2),
              std::pow(2.0, 0.592), 1e-12);
}

TEST(LateralSpreadEstimates, ComputeWhatTheSiteGivesAndFlagTheRange) {
  SiteInputs site;
  site.liquefied_thickness = 0.25;
  site.slope_percent = 4.2;
  auto e = estimate_lateral_spread(site);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].method, "hamada_1986");
  EXPECT_TRUE(e[0].computed);
  EXPECT_NEAR(e[0].displacement, 0.6050357, 1e-7);
  EXPECT_NEAR(e[0].low, 0.5 * 0.6050357, 1e-7);  // Hamada et al. 1994: half to twice
  EXPECT_NEAR(e[0].high, 2 * 0.6050357, 1e-7);
  EXPECT_FALSE(e[1].computed);  // Youd needs the earthquake and the soil
  EXPECT_EQ(e[1].missing, "magnitude, distance_km, free_face_ratio_percent, t15, f15_percent, d50_15_mm");
  EXPECT_EQ(e[2].missing, "magnitude, distance_km, t15, f15_percent, d50_15_mm");

  site.magnitude = 7.5;
  site.distance_km = 10;
  site.slope_percent = 1.0;
  site.t15 = 5;
  site.f15_percent = 10;
  site.d50_15_mm = 0.3;
  e = estimate_lateral_spread(site);
  EXPECT_FALSE(e[1].computed);  // no free face
  ASSERT_TRUE(e[2].computed);
  EXPECT_NEAR(e[2].displacement, 4.637533, 1e-6);
  EXPECT_TRUE(e[2].warnings.empty());
  // one log standard deviation (0.197, Youd et al. 2002): x 10^0.197 = 1.5740 -> 2.946 to 7.299 m
  EXPECT_NEAR(e[2].low, 4.637533 / std::pow(10.0, 0.197), 1e-6);
  EXPECT_NEAR(e[2].high, 7.2994, 1e-3);
  // outside the case histories (thesis §1.2: 6 <= M <= 8, 1 <= T15 <= 15 m): said, not refused
  site.magnitude = 8.6;
  site.t15 = 0.25;
  e = estimate_lateral_spread(site);
  ASSERT_EQ(e[2].warnings.size(), 2u);
  EXPECT_NE(e[2].warnings[0].find("magnitude = 8.6"), std::string::npos) << e[2].warnings[0];
  EXPECT_NE(e[2].warnings[1].find("t15 = 0.25 m"), std::string::npos) << e[2].warnings[1];
}

TEST(ResidualStrength, OlsonStark2002AndIdrissBoulanger2008) {
  using namespace liqsph::rheology;
  // Olson & Stark 2002: 0.03 + 0.0075 (N1)60; (N1)60 = 8 -> 0.09, 12 -> 0.12
  EXPECT_NEAR(olson_stark_2002_ratio(8), 0.09, 1e-15);
  EXPECT_NEAR(olson_stark_2002_ratio(12), 0.12, 1e-15);
  // Idriss & Boulanger 2008, N = 10: exp(10/16 + (-6/21.2)^3 - 3) = exp(-2.3976698) = 0.0909296;
  // negligible void redistribution: times 1 + exp(10/2.4 - 6.6) = 1.0877414 -> 0.0989081
  EXPECT_NEAR(idriss_boulanger_2008_ratio(10, VoidRedistribution::Significant, 30), 0.0909296, 1e-7);
  EXPECT_NEAR(idriss_boulanger_2008_ratio(10, VoidRedistribution::Negligible, 30), 0.0989081, 1e-7);
  // N = 0: exp(-(16/21.2)^3 - 3) = exp(-3.4298767) = 0.0323907
  EXPECT_NEAR(idriss_boulanger_2008_ratio(0, VoidRedistribution::Significant, 30), 0.0323907, 1e-7);
  // dense soil (N = 20, negligible: 1.165) is bounded by tan(phi'): tan 30 deg = 0.5773503
  EXPECT_NEAR(idriss_boulanger_2008_ratio(20, VoidRedistribution::Negligible, 30), 0.5773503, 1e-7);
}

TEST(EffectiveStressYield, ReadsPressureLessThePorePressureBelowTheWaterTable) {
  // u = rho_w |g_y| (level - y) below the table, 0 above
  const WaterTableSpec table{1.0, 1000.0};
  EXPECT_NEAR(rheology::hydrostatic_pore_pressure(table, -9.81, 0.25), 1000 * 9.81 * 0.75, 1e-9);
  EXPECT_EQ(rheology::hydrostatic_pore_pressure(table, -9.81, 1.5), 0.0);
  // a slope tilts gravity: only its normal component g cos(theta) loads the pore water
  EXPECT_NEAR(rheology::hydrostatic_pore_pressure(table, -9.80, 0.0), 9800.0, 1e-9);

  // Bingham with tau = 0.09 p' (Olson & Stark, (N1)60 = 8): soil of 1900 kg/m^3 at 2 m under a
  // water table at the surface: p = 1900 g 2, u = 1000 g 2, p' = 900 g 2 = 17,658 Pa
  MaterialSpec m;
  m.name = "sand";
  m.density = 1900;
  RheologySpec r;
  r.model = "bingham";
  r.parameters.set("plastic_viscosity", 1.0);
  r.yield_stress = {0.0, 0.09, true};
  m.rheology = r;
  const auto model = rheology::make_model(m);
  const double p = 1900 * 9.81 * 2, u = 1000 * 9.81 * 2;
  const auto s = model->evaluate({1.0, p, 0.0, u});
  EXPECT_NEAR(s.yield_stress, 0.09 * 900 * 9.81 * 2, 1e-9);
  // the same law on total pressure (the thesis's eq. 4.2) ignores u
  m.rheology->yield_stress.effective = false;
  EXPECT_NEAR(rheology::make_model(m)->evaluate({1.0, p, 0.0, u}).yield_stress, 0.09 * p, 1e-9);
  // above the water table's pressure (p < u, a suction) there is no strength
  m.rheology->yield_stress.effective = true;
  EXPECT_EQ(rheology::make_model(m)->evaluate({1.0, 0.5 * u, 0.0, u}).yield_stress, 0.0);
}

}  // namespace

namespace {

TEST(LambDrag, OseenCylinderDragPerLength) {
  // White's form: C_D = 8 pi / (Re (2.002 - ln Re)), F/L = C_D 1/2 rho V^2 d. The pile of
  // thesis §4.5 (d = 22 mm) at V = 0.085 m/s in soil of 1800 kg/m^3 with mu = 500 Pa s:
  // Re = 0.006732, ln Re = -5.000883, F/L = 4 pi 500 0.085 / 7.002871 = 76.262 N/m
  const double mu = 500, V = 0.085, d = 0.022, rho = 1800;
  const double re = rho * V * d / mu;
  const double white = 8 * std::numbers::pi / (re * (2.002 - std::log(re))) * 0.5 * rho * V * V * d;
  EXPECT_NEAR(reference::lamb_cylinder_drag_per_length(mu, V, d, rho), white, 2e-4 * white);
  EXPECT_NEAR(reference::lamb_cylinder_drag_per_length(mu, V, d, rho), 76.262, 0.001);
}

}  // namespace

namespace {

// Youd, Hansen & Bartlett 2002 against their own case histories: the 484 displacement
// vectors their equations were fitted to (tests/core/data/, from the authors' spreadsheet).
// The paper reports the fit's standard deviation of log10 DH as 0.197 and R^2 = 83.6 %.
// Our equations on their data must give that fit back: an error in any coefficient moves
// the mean residual off 0 and the scatter off 0.197.
TEST(Youd2002, RefitsTheCaseHistoriesTheirEquationsCameFrom) {
  std::ifstream in(std::string(LIQSPH_SOURCE_DIR) + "/tests/core/data/youd_hansen_bartlett_2002_case_histories.csv");
  ASSERT_TRUE(in) << "the case-history file is missing";
  std::string line;
  std::vector<double> residual, observed;
  int free_face = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("earthquake", 0) == 0) continue;
    std::stringstream ss(line.substr(line.find(',') + 1));
    double v[9];
    char comma;
    for (int k = 0; k < 9; ++k) ss >> v[k] >> comma;
    const double dh = v[0], M = v[2], R = v[3], T = v[4], F = v[5], D = v[6], W = v[7], S = v[8];
    const double predicted = v[1] == 1 ? youd_2002_free_face(M, R, W, T, F, D) : youd_2002_ground_slope(M, R, S, T, F, D);
    free_face += v[1] == 1;
    residual.push_back(std::log10(dh) - std::log10(predicted));
    observed.push_back(std::log10(dh));
  }
  ASSERT_EQ(residual.size(), 484u);
  EXPECT_EQ(free_face, 228);
  double mean = 0, sse = 0, ybar = 0, sst = 0;
  for (std::size_t i = 0; i < residual.size(); ++i) mean += residual[i], sse += residual[i] * residual[i], ybar += observed[i];
  mean /= residual.size();
  ybar /= observed.size();
  for (double y : observed) sst += (y - ybar) * (y - ybar);
  const double sigma = std::sqrt(sse / (residual.size() - 8));  // 8 coefficients fitted
  const double r2 = 1.0 - sse / sst;
  std::printf("484 case histories: mean log10 residual %.4f, sigma %.4f (paper 0.197), R^2 %.4f (paper 0.836)\n", mean,
              sigma, r2);
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(sigma, kYoud2002Log10Sigma, 0.002);
  EXPECT_NEAR(r2, 0.836, 0.003);
}

}  // namespace
