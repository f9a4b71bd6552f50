#pragma once
// Batch kernels for the double-precision blend: exp and |τ|^c over arrays, written as
// plain arithmetic so the compiler vectorises them (SSE2 everywhere; AVX2 with FMA, the
// x86-64-v3 level, where the CPU has it, chosen at run time). They implement exactly the
// formulas of dominance.h; the tests compare both paths.
//
// Accuracy: within 2 ulp of std::exp / std::log for the arguments the blend produces
// (|x| < 700 for exp, positive normal numbers for log).

#include <cstddef>

namespace dvm::model::fast {

// x[i] ← exp(x[i]); arguments below −700 give 0.
void ExpInPlace(double* x, size_t n);

// out[i] ← log_alpha[i] − theta[i] · |tau[i]|^c, with |0|^c = 0 (paper eq. 1, 2).
void LogDominance(const double* tau, const double* log_alpha, const double* theta, double c,
                  size_t n, double* out);

// out[i] ← log_alpha[i] − θ · |peak[i] − t|^c, θ = theta_before[i] at or before the peak
// (peak ≥ t) and theta_after[i] after it: the dominance of a run of phones at one time.
void LogDominanceAt(const double* peak_ms, double t_ms, const double* log_alpha,
                    const double* theta_before, const double* theta_after, double c, size_t n,
                    double* out);

// x[i] ← exp(x[i] − shift), and returns Σ x[i] (after) and Σ x[i]·weight[i] in *dot.
double ExpShiftedSum(double* x, double shift, const double* weight, size_t n, double* dot);

// |a|^c for one number, |0|^c = 0 (same kernel as above).
double PowAbs(double a, double c);

// Rows of the curve blender: one term over a run of sample times t[0..n).
// Phone (eq. 1, 2): out[k] = log α − θ · |peak − t[k]|^c, θ before or after the peak.
void PhoneRow(double peak_ms, double log_alpha, double theta_before, double theta_after,
              double c, const double* t_ms, size_t n, double* out);
// Left silence (eq. 3): out[k] = log α + sgn(τ) θ |τ|^c, τ = centre − t[k].
// Right silence (eq. 4): out[k] = log α − sgn(τ) θ |τ|^c.
void SilenceRow(double centre_ms, double log_alpha, double theta, double c, bool left,
                const double* t_ms, size_t n, double* out);
// Elementwise helpers: a[k] = min(a[k], b[k]); m[k] = max(m[k], row[k]).
void MinInto(double* a, const double* b, size_t n);
void MaxInto(double* m, const double* row, size_t n);
// w = exp(row[k] − shift[k]); num[k] += w · target; den[k] += w.
void AccumulateRow(const double* row, const double* shift, double target, size_t n,
                   double* num, double* den);

}  // namespace dvm::model::fast
