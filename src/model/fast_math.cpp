#include "model/fast_math.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace dvm::model::fast {
namespace {

constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kInvLn2 = 1.44269504088896338700e+00;

inline double BitsToDouble(uint64_t bits) {
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

inline uint64_t DoubleToBits(double d) {
  uint64_t bits;
  std::memcpy(&bits, &d, sizeof bits);
  return bits;
}

// exp(x) for −708 < x < 709: x = n ln2 + r, |r| ≤ ln2/2, exp(r) by its Taylor series to
// r^13 (truncation below 2e-16 relative), times 2^n built in the exponent bits.
// Rounding and the integer 2^n are done with the 1.5·2^52 trick so that no conversion
// between double and int64 (not vectorisable before AVX-512) is needed.
constexpr double kRoundMagic = 6755399441055744.0;  // 1.5 · 2^52

inline double ExpKernel(double x) {
  const double shifted = x * kInvLn2 + kRoundMagic;
  const double n = shifted - kRoundMagic;
  const double r = (x - n * kLn2Hi) - n * kLn2Lo;
  double p = 1.0 / 6227020800.0;  // 1/13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  return p * BitsToDouble((DoubleToBits(shifted) + 1023) << 52);
}

// log(x) for positive normal x: x = m 2^e with m in [√½, √2), log m = 2 atanh(s),
// s = (m − 1)/(m + 1), |s| < 0.172, series to s^21.
inline double LogKernel(double x) {
  const uint64_t bits = DoubleToBits(x);
  double e = BitsToDouble(0x4330000000000000ULL | ((bits >> 52) & 0x7ff)) -
             (4503599627370496.0 + 1023.0);  // the exponent, via 2^52 + k
  double m = BitsToDouble((bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);
  const double high = m > 1.4142135623730951 ? 1.0 : 0.0;
  m *= 1.0 - 0.5 * high;
  e += high;
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double p = 1.0 / 21.0;
  p = p * s2 + 1.0 / 19.0;
  p = p * s2 + 1.0 / 17.0;
  p = p * s2 + 1.0 / 15.0;
  p = p * s2 + 1.0 / 13.0;
  p = p * s2 + 1.0 / 11.0;
  p = p * s2 + 1.0 / 9.0;
  p = p * s2 + 1.0 / 7.0;
  p = p * s2 + 1.0 / 5.0;
  p = p * s2 + 1.0 / 3.0;
  p = p * s2 + 1.0;
  return e * kLn2Hi + (2.0 * s * p + e * kLn2Lo);
}

}  // namespace

__attribute__((target_clones("arch=x86-64-v3", "default")))
void ExpInPlace(double* x, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    const double v = x[i];
    const double keep = v >= -700.0 ? 1.0 : 0.0;
    x[i] = keep * ExpKernel(std::min(std::max(v, -700.0), 700.0));
  }
}

__attribute__((target_clones("arch=x86-64-v3", "default")))
void LogDominance(const double* tau, const double* log_alpha, const double* theta, double c,
                  size_t n, double* out) {
  if (c == 1.0) {
    for (size_t i = 0; i < n; ++i) out[i] = log_alpha[i] - theta[i] * std::fabs(tau[i]);
    return;
  }
  for (size_t i = 0; i < n; ++i) {
    const double a = std::fabs(tau[i]);
    const double nonzero = a > 1e-300 ? 1.0 : 0.0;
    const double power = ExpKernel(c * LogKernel(std::max(a, 1e-300)));
    out[i] = log_alpha[i] - theta[i] * (nonzero * power);
  }
}

__attribute__((target_clones("arch=x86-64-v3", "default")))
void LogDominanceAt(const double* peak_ms, double t_ms, const double* log_alpha,
                    const double* theta_before, const double* theta_after, double c, size_t n,
                    double* out) {
  if (c == 1.0) {
    for (size_t i = 0; i < n; ++i) {
      const double tau = peak_ms[i] - t_ms;
      const double theta = tau >= 0.0 ? theta_before[i] : theta_after[i];
      out[i] = log_alpha[i] - theta * std::fabs(tau);
    }
    return;
  }
  for (size_t i = 0; i < n; ++i) {
    const double tau = peak_ms[i] - t_ms;
    const double theta = tau >= 0.0 ? theta_before[i] : theta_after[i];
    const double a = std::fabs(tau);
    const double nonzero = a > 1e-300 ? 1.0 : 0.0;
    const double power = ExpKernel(c * LogKernel(std::max(a, 1e-300)));
    out[i] = log_alpha[i] - theta * (nonzero * power);
  }
}

__attribute__((target_clones("arch=x86-64-v3", "default")))
static void ExpShiftedInPlace(double* x, double shift, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    const double v = x[i] - shift;
    const double keep = v >= -700.0 ? 1.0 : 0.0;
    x[i] = keep * ExpKernel(std::min(std::max(v, -700.0), 700.0));
  }
}

double ExpShiftedSum(double* x, double shift, const double* weight, size_t n, double* dot) {
  ExpShiftedInPlace(x, shift, n);
  // Four running sums: the compiler may not reorder a floating-point sum itself.
  double sum[4] = {0, 0, 0, 0}, weighted[4] = {0, 0, 0, 0};
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    for (int k = 0; k < 4; ++k) {
      sum[k] += x[i + k];
      weighted[k] += x[i + k] * weight[i + k];
    }
  }
  for (; i < n; ++i) {
    sum[0] += x[i];
    weighted[0] += x[i] * weight[i];
  }
  *dot = (weighted[0] + weighted[1]) + (weighted[2] + weighted[3]);
  return (sum[0] + sum[1]) + (sum[2] + sum[3]);
}

double PowAbs(double a, double c) {
  a = std::fabs(a);
  if (a == 0.0) return 0.0;
  if (c == 1.0) return a;
  return ExpKernel(c * LogKernel(a));
}

namespace {

// |a|^c with |0|^c = 0, branch-free so that loops around it vectorise.
inline double PowAbsKernel(double a, double c) {
  const double nonzero = a > 1e-300 ? 1.0 : 0.0;
  return nonzero * ExpKernel(c * LogKernel(std::max(a, 1e-300)));
}

}  // namespace

__attribute__((target_clones("arch=x86-64-v3", "default")))
void PhoneRow(double peak_ms, double log_alpha, double theta_before, double theta_after,
              double c, const double* t_ms, size_t n, double* out) {
  if (c == 1.0) {
    for (size_t k = 0; k < n; ++k) {
      const double tau = peak_ms - t_ms[k];
      out[k] = log_alpha - (tau >= 0.0 ? theta_before : theta_after) * std::fabs(tau);
    }
    return;
  }
  for (size_t k = 0; k < n; ++k) {
    const double tau = peak_ms - t_ms[k];
    const double theta = tau >= 0.0 ? theta_before : theta_after;
    out[k] = log_alpha - theta * PowAbsKernel(std::fabs(tau), c);
  }
}

__attribute__((target_clones("arch=x86-64-v3", "default")))
void SilenceRow(double centre_ms, double log_alpha, double theta, double c, bool left,
                const double* t_ms, size_t n, double* out) {
  const double side = left ? 1.0 : -1.0;
  for (size_t k = 0; k < n; ++k) {
    const double tau = centre_ms - t_ms[k];
    const double sign = tau >= 0.0 ? side : -side;
    const double power = c == 1.0 ? std::fabs(tau) : PowAbsKernel(std::fabs(tau), c);
    out[k] = log_alpha + sign * theta * power;
  }
}

void MinInto(double* a, const double* b, size_t n) {
  for (size_t k = 0; k < n; ++k) a[k] = std::min(a[k], b[k]);
}

void MaxInto(double* m, const double* row, size_t n) {
  for (size_t k = 0; k < n; ++k) m[k] = std::max(m[k], row[k]);
}

__attribute__((target_clones("arch=x86-64-v3", "default")))
void AccumulateRow(const double* row, const double* shift, double target, size_t n,
                   double* num, double* den) {
  for (size_t k = 0; k < n; ++k) {
    const double v = row[k] - shift[k];
    const double keep = v >= -700.0 ? 1.0 : 0.0;
    const double w = keep * ExpKernel(std::max(v, -700.0));
    num[k] += w * target;
    den[k] += w;
  }
}

}  // namespace dvm::model::fast
