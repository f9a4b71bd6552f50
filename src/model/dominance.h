#pragma once
// The dominance functions of the DB-DVM (paper eq. 1–4), in the log domain, templated on
// the scalar so that synthesis (double) and fitting (ceres::Jet) share one truth.
//
// τ is "peak time minus t" in ms: τ ≥ 0 at or before the peak, τ < 0 after it.
//
//   double log_d = dvm::model::LogPhoneDominance(tau_ms, terms, c);
//
// Only arithmetic, comparisons through ScalarPart(), and unqualified exp/log/pow appear
// here, so argument-dependent lookup finds ceres' overloads for Jets without this header
// including Ceres.

#include <cmath>
#include <type_traits>

#include "model/fast_math.h"

namespace dvm::model {

inline double ScalarPart(double x) { return x; }
// Any automatic-differentiation scalar with a value member `a` (ceres::Jet has one).
template <typename T>
double ScalarPart(const T& x) {
  return ScalarPart(x.a);
}

template <typename T>
struct VisemeTerms {
  T log_alpha;     // log α, α > 0
  T theta_before;  // > 0
  T theta_after;   // > 0
  T offset_ms;     // peak minus acoustic centre
  T target;
  // Closure rule (paper eq. 7), when this viseme is designated for this parameter.
  bool has_closure = false;
  T closure_ratio;      // C
  T closure_window_ms;  // W
};

template <typename T>
struct SilenceTerms {
  T target;  // T_0
  T left_log_alpha, left_theta, left_offset_ms;    // log α_L, θ_L, l
  T right_log_alpha, right_theta, right_offset_ms; // log α_R, θ_R, r
};

// |τ|^c with a zero value and zero derivative at τ = 0. The true derivative of |τ|^c at 0
// is 0 for c > 1, undefined for c = 1 and infinite for c < 1; pow(0, c) under automatic
// differentiation gives NaN or inf there, which would poison a whole Ceres step when a
// frame falls exactly on a peak. Zero is a valid subgradient in every case.
template <typename T>
T PowAbs(const T& tau, const T& c) {
  using std::pow;
  const double tau_scalar = ScalarPart(tau);
  if (tau_scalar == 0.0) return T(0.0);
  const T magnitude = tau_scalar < 0.0 ? T(-tau) : tau;
  if constexpr (std::is_same_v<T, double>) {
    return fast::PowAbs(magnitude, c);
  } else {
    return pow(magnitude, c);
  }
}

// Paper eq. 1 (τ ≥ 0) and eq. 2 (τ < 0).
template <typename T>
T LogPhoneDominance(const T& tau, const VisemeTerms<T>& v, const T& c) {
  const T& theta = ScalarPart(tau) >= 0.0 ? v.theta_before : v.theta_after;
  return v.log_alpha - theta * PowAbs(tau, c);
}

// Paper eq. 3: left silence, τ = t_on + l − t. Large long before the onset.
template <typename T>
T LogLeftSilence(const T& tau, const SilenceTerms<T>& s, const T& c) {
  const T power = s.left_theta * PowAbs(tau, c);
  return ScalarPart(tau) >= 0.0 ? T(s.left_log_alpha + power) : T(s.left_log_alpha - power);
}

// Paper eq. 4: right silence, τ = t_off + r − t. Large long after the offset.
template <typename T>
T LogRightSilence(const T& tau, const SilenceTerms<T>& s, const T& c) {
  const T power = s.right_theta * PowAbs(tau, c);
  return ScalarPart(tau) >= 0.0 ? T(s.right_log_alpha - power)
                                : T(s.right_log_alpha + power);
}

// Paper eq. 7, in the log domain: within |τ| < W of a closure viseme's peak its dominance is
// D0 + (C·S − D0)(1 − |τ|/W), S the sum of all other terms' dominance (log S given) and D0
// its own dominance at |τ| = W on the same side (θ given for that side).
template <typename T>
T LogClosureDominance(const T& abs_tau, const T& theta, const VisemeTerms<T>& v, const T& c,
                      const T& log_others) {
  using std::exp;
  using std::log;
  const T log_d0 = v.log_alpha - theta * PowAbs(v.closure_window_ms, c);
  const T u = T(1.0) - abs_tau / v.closure_window_ms;  // 1 at the peak, 0 at |τ| = W
  const T closing = log(v.closure_ratio) + log_others + log(u);
  if (!(ScalarPart(u) < 1.0)) return closing;
  const T fading = log_d0 + log(T(1.0) - u);
  const double top = ScalarPart(closing) > ScalarPart(fading) ? ScalarPart(closing) : ScalarPart(fading);
  return top + log(exp(closing - top) + exp(fading - top));
}

}  // namespace dvm::model
