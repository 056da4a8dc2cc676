#pragma once
/// @file
/// Discrete linear filters for motion cueing, as small value types: one first- or second-order
/// section (coefficients) and its state. Higher orders are cascades of sections (a third-order
/// high-pass is a second-order high-pass followed by a first-order one).
///
/// A section is H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2), run in transposed
/// direct form II. The design functions discretise a continuous H(s) with the bilinear
/// (Tustin) transform prewarped at one frequency w_p:
///
///     s = K (1 - z^-1) / (1 + z^-1),   K = w_p / tan(w_p T / 2),
///
/// so the discrete response at w equals the continuous one at K tan(w T / 2), exactly (and at
/// w_p itself, exactly the continuous one). Tustin maps the stable half-plane into the unit
/// disc, so a stable continuous filter stays stable at any period T; the prewarp only needs
/// 0 < w_p T < pi (below Nyquist). High-pass designs have their zeros at z = 1 exactly
/// (b0 + b1 + b2 == 0 in floating point), so they pass no DC at all.
///
/// Units: frequencies in rad/s, periods in s. Every function here is pure, `noexcept` and
/// real-time safe; the design functions abort (TELEOP_DEMAND) on a frequency or period that
/// is not finite and > 0 or a prewarp at or above Nyquist, which is a caller bug: configs are
/// validated before a filter is designed.

#include <complex>

namespace teleop::cueing {

/// Coefficients of one section (a first-order section has b2 = a2 = 0). Default: identity.
struct FilterSection {
  double b0 = 1.0;
  double b1 = 0.0;
  double b2 = 0.0;
  double a1 = 0.0;
  double a2 = 0.0;
};

/// The two delay registers of transposed direct form II.
struct FilterSectionState {
  double s1 = 0.0;
  double s2 = 0.0;
};

/// One sample through one section: returns the output, updates `state`. Real-time safe.
[[nodiscard]] double FilterStep(const FilterSection& section, FilterSectionState& state,
                                double input) noexcept;

/// The state in which the section rests with a constant `input` (output = DC gain * input),
/// e.g. to start a filter without a start-up transient. Real-time safe.
[[nodiscard]] FilterSectionState FilterRestingState(const FilterSection& section,
                                                    double input) noexcept;

/// Discrete frequency response H(e^{j w T}) at `frequency_radps`. Real-time safe.
[[nodiscard]] std::complex<double> FrequencyResponse(const FilterSection& section,
                                                     double frequency_radps,
                                                     double period_s) noexcept;

/// Tustin of (beta1 s + beta0) / (s + alpha0), prewarped at `prewarp_radps` (0: not
/// prewarped, K = 2 / T, exact at DC).
[[nodiscard]] FilterSection TustinFirstOrder(double beta1, double beta0, double alpha0,
                                             double prewarp_radps, double period_s) noexcept;

/// Tustin of (beta2 s^2 + beta1 s + beta0) / (s^2 + alpha1 s + alpha0), prewarped at
/// `prewarp_radps` (0: not prewarped).
[[nodiscard]] FilterSection TustinSecondOrder(double beta2, double beta1, double beta0,
                                              double alpha1, double alpha0, double prewarp_radps,
                                              double period_s) noexcept;

/// s / (s + w_c), prewarped at w_c.
[[nodiscard]] FilterSection FirstOrderHighPass(double corner_radps, double period_s) noexcept;

/// w_c / (s + w_c), prewarped at w_c.
[[nodiscard]] FilterSection FirstOrderLowPass(double corner_radps, double period_s) noexcept;

/// s^2 / (s^2 + 2 zeta w_n s + w_n^2), prewarped at w_n.
[[nodiscard]] FilterSection SecondOrderHighPass(double natural_frequency_radps,
                                                double damping_ratio, double period_s) noexcept;

/// w_n^2 / (s^2 + 2 zeta w_n s + w_n^2), prewarped at w_n.
[[nodiscard]] FilterSection SecondOrderLowPass(double natural_frequency_radps,
                                               double damping_ratio, double period_s) noexcept;

/// w_c s / (s + w_c): a derivative low-passed at w_c (a "dirty derivative"). Not prewarped,
/// so that its low-frequency gain is exactly that of d/dt (a sampled ramp gives its slope).
[[nodiscard]] FilterSection FilteredDerivative(double corner_radps, double period_s) noexcept;

/// True when a filter with this frequency can be designed at this period: both finite and
/// > 0, and w T below a safety margin of Nyquist (w T <= pi / 2, a quarter of the sample
/// rate), where the prewarped Tustin map is still well conditioned.
[[nodiscard]] bool FrequencyFitsPeriod(double frequency_radps, double period_s) noexcept;

}  // namespace teleop::cueing
