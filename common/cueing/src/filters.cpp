#include "teleop/cueing/filters.hpp"

#include <cmath>
#include <numbers>

#include "teleop/core/demand.hpp"

namespace teleop::cueing {
namespace {

double PrewarpedK(double prewarp_radps, double period_s) noexcept {
  TELEOP_DEMAND(std::isfinite(period_s) && period_s > 0.0, "filter period must be finite and > 0");
  TELEOP_DEMAND(std::isfinite(prewarp_radps) && prewarp_radps >= 0.0 &&
                    prewarp_radps * period_s < std::numbers::pi,
                "filter prewarp frequency must be finite, >= 0 and below Nyquist");
  if (prewarp_radps == 0.0) return 2.0 / period_s;  // no prewarp: exact at DC
  return prewarp_radps / std::tan(prewarp_radps * period_s / 2.0);
}

}  // namespace

double FilterStep(const FilterSection& f, FilterSectionState& state, double input) noexcept {
  const double output = f.b0 * input + state.s1;
  state.s1 = f.b1 * input - f.a1 * output + state.s2;
  state.s2 = f.b2 * input - f.a2 * output;
  return output;
}

FilterSectionState FilterRestingState(const FilterSection& f, double input) noexcept {
  const double dc_gain = (f.b0 + f.b1 + f.b2) / (1.0 + f.a1 + f.a2);
  const double output = dc_gain * input;
  FilterSectionState state;
  state.s2 = f.b2 * input - f.a2 * output;
  state.s1 = f.b1 * input - f.a1 * output + state.s2;
  return state;
}

std::complex<double> FrequencyResponse(const FilterSection& f, double frequency_radps,
                                       double period_s) noexcept {
  const std::complex<double> z1 = std::polar(1.0, -frequency_radps * period_s);  // z^-1
  const std::complex<double> z2 = z1 * z1;
  return (f.b0 + f.b1 * z1 + f.b2 * z2) / (1.0 + f.a1 * z1 + f.a2 * z2);
}

FilterSection TustinFirstOrder(double beta1, double beta0, double alpha0, double prewarp_radps,
                               double period_s) noexcept {
  const double k = PrewarpedK(prewarp_radps, period_s);
  const double a0 = k + alpha0;
  FilterSection f;
  f.b0 = (beta1 * k + beta0) / a0;
  f.b1 = (-beta1 * k + beta0) / a0;
  f.a1 = (alpha0 - k) / a0;
  return f;
}

FilterSection TustinSecondOrder(double beta2, double beta1, double beta0, double alpha1,
                                double alpha0, double prewarp_radps, double period_s) noexcept {
  const double k = PrewarpedK(prewarp_radps, period_s);
  const double k2 = k * k;
  const double a0 = k2 + alpha1 * k + alpha0;
  FilterSection f;
  f.b0 = (beta2 * k2 + beta1 * k + beta0) / a0;
  f.b1 = (2.0 * beta0 - 2.0 * beta2 * k2) / a0;
  f.b2 = (beta2 * k2 - beta1 * k + beta0) / a0;
  f.a1 = (2.0 * alpha0 - 2.0 * k2) / a0;
  f.a2 = (k2 - alpha1 * k + alpha0) / a0;
  return f;
}

FilterSection FirstOrderHighPass(double corner_radps, double period_s) noexcept {
  FilterSection f = TustinFirstOrder(1.0, 0.0, corner_radps, corner_radps, period_s);
  f.b1 = -f.b0;  // the zero exactly at z = 1: no DC leaks through rounding
  return f;
}

FilterSection FirstOrderLowPass(double corner_radps, double period_s) noexcept {
  FilterSection f = TustinFirstOrder(0.0, corner_radps, corner_radps, corner_radps, period_s);
  // The zero exactly at z = -1 and the DC gain exactly one in the stored coefficients.
  f.b0 = 0.5 * (1.0 + f.a1);
  f.b1 = f.b0;
  return f;
}

FilterSection SecondOrderHighPass(double natural_frequency_radps, double damping_ratio,
                                  double period_s) noexcept {
  const double w = natural_frequency_radps;
  FilterSection f = TustinSecondOrder(1.0, 0.0, 0.0, 2.0 * damping_ratio * w, w * w, w, period_s);
  f.b1 = -2.0 * f.b0;  // the double zero exactly at z = 1
  f.b2 = f.b0;
  return f;
}

FilterSection SecondOrderLowPass(double natural_frequency_radps, double damping_ratio,
                                 double period_s) noexcept {
  const double w = natural_frequency_radps;
  FilterSection f =
      TustinSecondOrder(0.0, 0.0, w * w, 2.0 * damping_ratio * w, w * w, w, period_s);
  // The double zero exactly at z = -1 and the DC gain exactly one in the stored coefficients
  // (computed apart, 1 + a1 + a2 and the numerator's sum differ by rounding, which the small
  // 1 + a1 + a2 of a low w T would amplify into a DC gain error).
  f.b0 = 0.25 * (1.0 + f.a1 + f.a2);
  f.b1 = 2.0 * f.b0;
  f.b2 = f.b0;
  return f;
}

FilterSection FilteredDerivative(double corner_radps, double period_s) noexcept {
  TELEOP_DEMAND(std::isfinite(corner_radps) && corner_radps > 0.0,
                "filter corner must be finite and > 0");
  // Not prewarped: a derivative must have the exact slope at low frequency (a ramp's slope),
  // which prewarping at the corner would scale by (w T / 2) / tan(w T / 2).
  FilterSection f = TustinFirstOrder(corner_radps, 0.0, corner_radps, 0.0, period_s);
  f.b1 = -f.b0;
  return f;
}

bool FrequencyFitsPeriod(double frequency_radps, double period_s) noexcept {
  return std::isfinite(frequency_radps) && frequency_radps > 0.0 && std::isfinite(period_s) &&
         period_s > 0.0 && frequency_radps * period_s <= std::numbers::pi / 2.0;
}

}  // namespace teleop::cueing
