// The discrete filters against their continuous prototypes: frequency responses (exact under
// the prewarped bilinear map), known values at the corner, step responses against the
// analytic ones, stability and DC behaviour.

#include "teleop/cueing/filters.hpp"

#include <cmath>
#include <complex>
#include <functional>
#include <numbers>

#include <gtest/gtest.h>

namespace teleop::cueing {
namespace {

using Complex = std::complex<double>;
constexpr Complex kJ{0.0, 1.0};

// The continuous frequency at which the prewarped Tustin section reproduces the discrete
// response at w: K tan(w T / 2), K = w_p / tan(w_p T / 2).
// Without prewarp (0), K = 2 / T.
double MappedFrequency(double w, double prewarp, double period) {
  const double k = prewarp == 0.0 ? 2.0 / period : prewarp / std::tan(prewarp * period / 2.0);
  return k * std::tan(w * period / 2.0);
}

void ExpectMatchesContinuous(const FilterSection& f, const std::function<Complex(Complex)>& h,
                             double prewarp, double period) {
  for (double w : {0.01, 0.3, 1.0, 2.5, 7.0, 40.0, 0.4 * std::numbers::pi / period}) {
    const Complex discrete = FrequencyResponse(f, w, period);
    const Complex continuous = h(kJ * MappedFrequency(w, prewarp, period));
    EXPECT_NEAR(std::abs(discrete - continuous), 0.0, 1e-9 * std::max(1.0, std::abs(continuous)))
        << "w = " << w << " rad/s, T = " << period << " s";
  }
}

TEST(Filters, ResponsesEqualTheContinuousOnesUnderThePrewarpedMap) {
  for (double period : {0.001, 0.01}) {
    const double wn = 2.0;
    const double zeta = 0.7;
    ExpectMatchesContinuous(
        SecondOrderHighPass(wn, zeta, period),
        [&](Complex s) { return s * s / (s * s + 2.0 * zeta * wn * s + wn * wn); }, wn, period);
    ExpectMatchesContinuous(
        SecondOrderLowPass(wn, zeta, period),
        [&](Complex s) { return wn * wn / (s * s + 2.0 * zeta * wn * s + wn * wn); }, wn, period);
    ExpectMatchesContinuous(FirstOrderHighPass(wn, period),
                            [&](Complex s) { return s / (s + wn); }, wn, period);
    ExpectMatchesContinuous(FirstOrderLowPass(wn, period),
                            [&](Complex s) { return wn / (s + wn); }, wn, period);
    ExpectMatchesContinuous(FilteredDerivative(wn, period),
                            [&](Complex s) { return wn * s / (s + wn); }, 0.0, period);
  }
}

TEST(Filters, CornerValuesAreTheAnalyticOnes) {
  const double period = 0.01;
  const double wn = 1.5;
  const double zeta = 0.5;
  // At w_n the second-order sections have |H| = 1 / (2 zeta) and a quarter turn of phase.
  const Complex hp2 = FrequencyResponse(SecondOrderHighPass(wn, zeta, period), wn, period);
  EXPECT_NEAR(std::abs(hp2), 1.0 / (2.0 * zeta), 1e-12);
  EXPECT_NEAR(std::arg(hp2), std::numbers::pi / 2.0, 1e-12);
  const Complex lp2 = FrequencyResponse(SecondOrderLowPass(wn, zeta, period), wn, period);
  EXPECT_NEAR(std::abs(lp2), 1.0 / (2.0 * zeta), 1e-12);
  EXPECT_NEAR(std::arg(lp2), -std::numbers::pi / 2.0, 1e-12);
  // First order at the corner: 1/sqrt(2), +-45 deg.
  const Complex hp1 = FrequencyResponse(FirstOrderHighPass(wn, period), wn, period);
  EXPECT_NEAR(std::abs(hp1), std::numbers::sqrt2 / 2.0, 1e-12);
  EXPECT_NEAR(std::arg(hp1), std::numbers::pi / 4.0, 1e-12);
  const Complex lp1 = FrequencyResponse(FirstOrderLowPass(wn, period), wn, period);
  EXPECT_NEAR(std::arg(lp1), -std::numbers::pi / 4.0, 1e-12);
  // DC: high-passes pass nothing (exactly), low-passes everything.
  EXPECT_EQ(std::abs(FrequencyResponse(SecondOrderHighPass(wn, zeta, period), 0.0, period)), 0.0);
  EXPECT_EQ(std::abs(FrequencyResponse(FirstOrderHighPass(wn, period), 0.0, period)), 0.0);
  EXPECT_NEAR(std::abs(FrequencyResponse(SecondOrderLowPass(wn, zeta, period), 0.0, period)), 1.0,
              1e-15);
  EXPECT_NEAR(std::abs(FrequencyResponse(FirstOrderLowPass(wn, period), 0.0, period)), 1.0, 1e-15);
}

// Filtering a long sine gives the amplitude that FrequencyResponse predicts: FilterStep runs
// the section that the coefficients describe.
TEST(Filters, StepReproducesTheFrequencyResponse) {
  const double period = 0.001;
  const FilterSection f = SecondOrderHighPass(2.0, 0.3, period);
  for (double w : {1.0, 2.0, 6.0}) {
    FilterSectionState state;
    double peak = 0.0;
    const int steps = 40000;
    for (int k = 0; k < steps; ++k) {
      const double y = FilterStep(f, state, std::sin(w * period * k));
      if (k > steps / 2) peak = std::max(peak, std::abs(y));
    }
    EXPECT_NEAR(peak, std::abs(FrequencyResponse(f, w, period)), 2e-3) << "w = " << w;
  }
}

// Unit step responses of critically damped sections against the closed forms. The bilinear
// map reads a sampled step as one that rose during the half period before the first sample,
// so the discrete response at k T is the continuous one at (k + 1/2) T, to O(T^2).
TEST(Filters, StepResponsesMatchTheClosedForms) {
  const double period = 0.001;
  const double w = 5.0;
  const FilterSection lp2 = SecondOrderLowPass(w, 1.0, period);
  const FilterSection hp2 = SecondOrderHighPass(w, 1.0, period);
  const FilterSection hp1 = FirstOrderHighPass(w, period);
  FilterSectionState s_lp2;
  FilterSectionState s_hp2;
  FilterSectionState s_hp1;
  double worst_lp2 = 0.0;
  double worst_hp2 = 0.0;
  double worst_hp1 = 0.0;
  for (int k = 0; k <= 3000; ++k) {
    const double t = period * (k + 0.5);
    const double e = std::exp(-w * t);
    worst_lp2 =
        std::max(worst_lp2, std::abs(FilterStep(lp2, s_lp2, 1.0) - (1.0 - (1.0 + w * t) * e)));
    worst_hp2 = std::max(worst_hp2, std::abs(FilterStep(hp2, s_hp2, 1.0) - (1.0 - w * t) * e));
    worst_hp1 = std::max(worst_hp1, std::abs(FilterStep(hp1, s_hp1, 1.0) - e));
  }
  EXPECT_LT(worst_lp2, 1e-5);
  EXPECT_LT(worst_hp2, 1e-4);
  EXPECT_LT(worst_hp1, 1e-4);
  // Settled: a high-pass output is zero and a low-pass one is one, to rounding (which direct
  // form amplifies by about 1 / (1 + a1 + a2) = 1 / (w T)^2 at a low w T).
  for (int k = 0; k < 10000; ++k) {
    (void)FilterStep(hp2, s_hp2, 1.0);
    (void)FilterStep(lp2, s_lp2, 1.0);
  }
  EXPECT_NEAR(FilterStep(hp2, s_hp2, 1.0), 0.0, 1e-10);
  EXPECT_NEAR(FilterStep(lp2, s_lp2, 1.0), 1.0, 1e-10);
}

TEST(Filters, PolesAreInsideTheUnitCircleUpToAQuarterOfTheSampleRate) {
  for (double period : {0.0001, 0.001, 0.01, 0.1}) {
    for (double w : {0.01, 1.0, 10.0, 100.0}) {
      if (!FrequencyFitsPeriod(w, period)) continue;
      for (double zeta : {0.1, 0.7, 1.0, 2.0}) {
        for (const FilterSection& f :
             {SecondOrderHighPass(w, zeta, period), SecondOrderLowPass(w, zeta, period)}) {
          // Roots of z^2 + a1 z + a2.
          const Complex disc = std::sqrt(Complex(f.a1 * f.a1 - 4.0 * f.a2, 0.0));
          EXPECT_LT(std::abs((-f.a1 + disc) / 2.0), 1.0) << w << " " << period << " " << zeta;
          EXPECT_LT(std::abs((-f.a1 - disc) / 2.0), 1.0) << w << " " << period << " " << zeta;
        }
      }
      EXPECT_LT(std::abs(FirstOrderHighPass(w, period).a1), 1.0);
    }
  }
}

TEST(Filters, RestingStateGivesTheSteadyOutputAtOnce) {
  const FilterSection lp = SecondOrderLowPass(3.0, 0.4, 0.001);
  FilterSectionState state = FilterRestingState(lp, 2.5);
  for (int k = 0; k < 100; ++k) EXPECT_NEAR(FilterStep(lp, state, 2.5), 2.5, 1e-11);
  const FilterSection d = FilteredDerivative(10.0, 0.01);
  FilterSectionState ds = FilterRestingState(d, 7.0);
  EXPECT_NEAR(FilterStep(d, ds, 7.0), 0.0, 1e-12);
}

TEST(Filters, FrequencyFitsPeriodRejectsWhatCannotBeDesigned) {
  EXPECT_TRUE(FrequencyFitsPeriod(1.0, 0.001));
  EXPECT_TRUE(FrequencyFitsPeriod(std::numbers::pi / 2.0, 1.0));
  EXPECT_FALSE(FrequencyFitsPeriod(2.0, 1.0));
  EXPECT_FALSE(FrequencyFitsPeriod(0.0, 0.001));
  EXPECT_FALSE(FrequencyFitsPeriod(-1.0, 0.001));
  EXPECT_FALSE(FrequencyFitsPeriod(std::nan(""), 0.001));
  EXPECT_FALSE(FrequencyFitsPeriod(1.0, 0.0));
}

}  // namespace
}  // namespace teleop::cueing
