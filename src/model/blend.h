#pragma once
// Blending of all dominance terms of an utterance into one parameter curve (paper eq. 5,
// 6), with the pause rule (intersection of right and left silence) and the bilabial
// closure rule (eq. 7). Templated on the scalar: double for synthesis, ceres::Jet for
// fitting; the fitter and `dvm synth` run this same code.
//
//   dvm::model::UtteranceLayout layout = ...;      // phones by viseme slot, stretches
//   dvm::model::ParameterTerms<double> terms = ...; // numbers of one mouth parameter
//   dvm::model::Blender<double> blend(layout, terms);
//   for (double t : times_ms) curve.push_back(blend.At(t));
//
// Everything is evaluated in the log domain and normalised by the largest term, so long
// pauses and θ·|τ|^c in the thousands stay finite. Terms whose log-dominance lies more
// than BlendOptions::prune_nats below the largest are skipped: the bound used to skip them
// is exact (a phone's dominance never exceeds max α · exp(−min θ · d^c) at distance d), so
// skipping changes the curve by less than exp(−prune_nats) relative.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <type_traits>
#include <utility>
#include <vector>

#include "model/dominance.h"
#include "model/fast_math.h"
#include "model/timeline.h"

namespace dvm::model {

// A speech phone of an utterance: its acoustic centre (SPEC §1: (start + end) / 2) and
// the slot of its viseme in ParameterTerms::visemes.
struct LayoutPhone {
  double centre_ms = 0.0;
  int viseme_slot = 0;
};

struct UtteranceLayout {
  std::vector<LayoutPhone> phones;       // time order
  std::vector<SpeechStretch> stretches;  // time order; pauses lie between consecutive ones
};

template <typename T>
struct ParameterTerms {
  std::vector<VisemeTerms<T>> visemes;  // by slot
  SilenceTerms<T> silence;
  T exponent_c;
};

enum class TermKind { kPhone, kLeadingSilence, kTrailingSilence, kPause };

// Which term: the phone index in the layout, or the pause index j (between stretches j
// and j + 1); 0 for the leading and trailing silence.
struct TermId {
  TermKind kind = TermKind::kPhone;
  int index = 0;
};

struct TermWeight {
  TermId id;
  double weight = 0.0;  // share of the blend, the shares at one time sum to 1
};

struct BlendOptions {
  double prune_nats = 40.0;
};

template <typename T>
class Blender {
 public:
  Blender(const UtteranceLayout& layout, const ParameterTerms<T>& terms,
          BlendOptions options = {});

  // F(t). Fastest when successive calls have non-decreasing t.
  T At(double t_ms) { return Evaluate(t_ms, nullptr); }
  // F(t), and the share of every term that was evaluated.
  T At(double t_ms, std::vector<TermWeight>* weights) { return Evaluate(t_ms, weights); }

 private:
  struct Term {
    T log_d;
    T target;
    double log_d_scalar;
    TermId id;
    int closure_phone;  // layout phone index when a closure rule applies, else -1
  };

  T Evaluate(double t_ms, std::vector<TermWeight>* weights);
  void MoveCursor(double t_ms);
  void PhoneReach(double t_ms, size_t* lo, size_t* hi) const;
  void AddTerm(const T& log_d, const T& target, TermId id, int closure_phone);
  void AddSilenceTerms(double t_ms);
  void AddPhoneTerm(int phone, double t_ms);
  void AddPhoneRange(size_t first, size_t last, double t_ms);  // sorted positions
  void ApplyClosureRules(double t_ms);
  double CutoffMs(double theta_min) const;

  const UtteranceLayout& layout_;
  const ParameterTerms<T>& terms_;
  BlendOptions options_;

  std::vector<int> order_;          // phone indices sorted by peak time
  std::vector<T> peak_ms_;          // by phone index
  std::vector<double> sorted_peak_ms_;
  std::vector<double> pause_right_centre_ms_;  // t_off + r per pause, ascending
  double max_log_alpha_ = -std::numeric_limits<double>::infinity();
  double min_theta_before_ = std::numeric_limits<double>::infinity();
  double min_theta_after_ = std::numeric_limits<double>::infinity();
  double max_window_ms_ = 0.0;
  double c_ = 1.0;
  size_t cursor_ = 0;
  double last_t_ms_ = -std::numeric_limits<double>::infinity();

  std::vector<Term> scratch_;
  // The double path evaluates phones and weights in vectorised batches.
  std::vector<double> sorted_log_alpha_, sorted_theta_before_, sorted_theta_after_;
  std::vector<double> sorted_target_, range_log_d_;
  std::vector<int> sorted_closure_;  // sorted positions of phones with a closure rule
  double max_log_ = -std::numeric_limits<double>::infinity();
};

// ---------------------------------------------------------------------------------------

template <typename T>
Blender<T>::Blender(const UtteranceLayout& layout, const ParameterTerms<T>& terms,
                    BlendOptions options)
    : layout_(layout), terms_(terms), options_(options) {
  c_ = ScalarPart(terms.exponent_c);
  const size_t n = layout.phones.size();
  peak_ms_.reserve(n);
  std::vector<double> peak_scalar(n);
  for (size_t i = 0; i < n; ++i) {
    const VisemeTerms<T>& v = terms.visemes[layout.phones[i].viseme_slot];
    peak_ms_.push_back(T(layout.phones[i].centre_ms) + v.offset_ms);
    peak_scalar[i] = ScalarPart(peak_ms_.back());
    max_log_alpha_ = std::max(max_log_alpha_, ScalarPart(v.log_alpha));
    min_theta_before_ = std::min(min_theta_before_, ScalarPart(v.theta_before));
    min_theta_after_ = std::min(min_theta_after_, ScalarPart(v.theta_after));
    if (v.has_closure) {
      max_window_ms_ = std::max(max_window_ms_, ScalarPart(v.closure_window_ms));
    }
  }
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0);
  std::stable_sort(order_.begin(), order_.end(),
                   [&](int a, int b) { return peak_scalar[a] < peak_scalar[b]; });
  sorted_peak_ms_.reserve(n);
  for (int i : order_) {
    sorted_peak_ms_.push_back(peak_scalar[i]);
    const VisemeTerms<T>& v = terms.visemes[layout.phones[i].viseme_slot];
    sorted_log_alpha_.push_back(ScalarPart(v.log_alpha));
    sorted_theta_before_.push_back(ScalarPart(v.theta_before));
    sorted_theta_after_.push_back(ScalarPart(v.theta_after));
    sorted_target_.push_back(ScalarPart(v.target));
    if (v.has_closure) sorted_closure_.push_back(static_cast<int>(sorted_peak_ms_.size() - 1));
  }

  const double r = ScalarPart(terms.silence.right_offset_ms);
  for (size_t j = 0; j + 1 < layout.stretches.size(); ++j) {
    pause_right_centre_ms_.push_back(layout.stretches[j].offset_ms + r);
  }
}

// The distance beyond which a phone on one side cannot come within prune_nats of the
// current largest term: max log α − θ_min·d^c < max_log − prune.
template <typename T>
double Blender<T>::CutoffMs(double theta_min) const {
  const double room = max_log_alpha_ - max_log_ + options_.prune_nats;
  if (room <= 0.0) return 0.0;
  if (!(theta_min > 0.0)) return std::numeric_limits<double>::infinity();
  return c_ == 1.0 ? room / theta_min : std::pow(room / theta_min, 1.0 / c_);
}

template <typename T>
void Blender<T>::AddTerm(const T& log_d, const T& target, TermId id, int closure_phone) {
  const double s = ScalarPart(log_d);
  scratch_.push_back(Term{log_d, target, s, id, closure_phone});
  if (s > max_log_) max_log_ = s;
}

// Leading silence (left term of the first onset), trailing silence (right term of the last
// offset), and each pause as min(right term of its offset, left term of its onset).
template <typename T>
void Blender<T>::AddSilenceTerms(double t_ms) {
  const auto& stretches = layout_.stretches;
  const SilenceTerms<T>& s = terms_.silence;
  const T& c = terms_.exponent_c;
  const T t(t_ms);
  AddTerm(LogLeftSilence(T(stretches.front().onset_ms) + s.left_offset_ms - t, s, c), s.target,
          {TermKind::kLeadingSilence, 0}, -1);
  AddTerm(LogRightSilence(T(stretches.back().offset_ms) + s.right_offset_ms - t, s, c),
          s.target, {TermKind::kTrailingSilence, 0}, -1);
  if (pause_right_centre_ms_.empty()) return;

  // Pause j is min(right term of offset j, left term of onset j + 1). For pauses whose
  // right-silence centre lies after t the right term decays with j, for those whose
  // left-silence centre lies before t the left term decays as j falls: each bounds the
  // pauses beyond it.
  const size_t first_right = static_cast<size_t>(
      std::lower_bound(pause_right_centre_ms_.begin(), pause_right_centre_ms_.end(), t_ms) -
      pause_right_centre_ms_.begin());
  const double l = ScalarPart(s.left_offset_ms);
  auto add_pause = [&](size_t j, bool right_side) {
    const T log_right =
        LogRightSilence(T(stretches[j].offset_ms) + s.right_offset_ms - t, s, c);
    const T log_left =
        LogLeftSilence(T(stretches[j + 1].onset_ms) + s.left_offset_ms - t, s, c);
    const double bound = ScalarPart(right_side ? log_right : log_left);
    const bool bounding = right_side || stretches[j + 1].onset_ms + l <= t_ms;
    if (bounding && bound < max_log_ - options_.prune_nats) return false;
    AddTerm(ScalarPart(log_right) < ScalarPart(log_left) ? log_right : log_left, s.target,
            {TermKind::kPause, static_cast<int>(j)}, -1);
    return true;
  };
  for (size_t j = first_right; j < pause_right_centre_ms_.size(); ++j) {
    if (!add_pause(j, true)) break;
  }
  for (size_t j = first_right; j-- > 0;) {
    if (!add_pause(j, false)) break;
  }
}

template <typename T>
void Blender<T>::AddPhoneTerm(int phone, double t_ms) {
  const VisemeTerms<T>& v = terms_.visemes[layout_.phones[phone].viseme_slot];
  const T tau = peak_ms_[phone] - T(t_ms);
  AddTerm(LogPhoneDominance(tau, v, terms_.exponent_c), v.target, {TermKind::kPhone, phone},
          v.has_closure ? phone : -1);
}

template <typename T>
void Blender<T>::AddPhoneRange(size_t first, size_t last, double t_ms) {
  for (size_t j = first; j < last; ++j) AddPhoneTerm(order_[j], t_ms);
}

// Paper eq. 7: within |τ| < W of a closure viseme's peak its dominance is replaced by
// D0 + (C·Σ_{k≠s} D_k − D0)(1 − |τ|/W), D0 being its own dominance at |τ| = W on the same
// side. The sum over the others uses their plain dominance (eq. 1–4), so two closure
// visemes next to each other do not feed on each other.
template <typename T>
void Blender<T>::ApplyClosureRules(double t_ms) {
  using std::exp;
  using std::log;
  bool any = false;
  for (const Term& term : scratch_) any = any || term.closure_phone >= 0;
  if (!any) return;

  const std::vector<Term> plain = scratch_;
  double plain_max = -std::numeric_limits<double>::infinity();
  for (const Term& term : plain) plain_max = std::max(plain_max, term.log_d_scalar);

  for (size_t i = 0; i < scratch_.size(); ++i) {
    Term& term = scratch_[i];
    if (term.closure_phone < 0) continue;
    const VisemeTerms<T>& v = terms_.visemes[layout_.phones[term.closure_phone].viseme_slot];
    const T tau = peak_ms_[term.closure_phone] - T(t_ms);
    const T abs_tau = ScalarPart(tau) < 0.0 ? T(-tau) : tau;
    if (!(ScalarPart(abs_tau) < ScalarPart(v.closure_window_ms))) continue;

    T others(0.0);
    for (size_t k = 0; k < plain.size(); ++k) {
      if (k != i) others = others + exp(plain[k].log_d - plain_max);
    }
    if (!(ScalarPart(others) > 0.0)) continue;
    const T log_others = log(others) + plain_max;

    const T& theta = ScalarPart(tau) >= 0.0 ? v.theta_before : v.theta_after;
    const T log_d = LogClosureDominance(abs_tau, theta, v, terms_.exponent_c, log_others);
    term.log_d = log_d;
    term.log_d_scalar = ScalarPart(log_d);
  }
  max_log_ = -std::numeric_limits<double>::infinity();
  for (const Term& term : scratch_) max_log_ = std::max(max_log_, term.log_d_scalar);
}

// The first phone whose peak is at or after t.
template <typename T>
void Blender<T>::MoveCursor(double t_ms) {
  if (t_ms >= last_t_ms_) {
    while (cursor_ < sorted_peak_ms_.size() && sorted_peak_ms_[cursor_] < t_ms) ++cursor_;
  } else {
    cursor_ = static_cast<size_t>(
        std::lower_bound(sorted_peak_ms_.begin(), sorted_peak_ms_.end(), t_ms) -
        sorted_peak_ms_.begin());
  }
  last_t_ms_ = t_ms;
}

// The sorted positions [lo, hi) of every phone that the bound cannot rule out, given the
// largest log-dominance found so far (max_log_), and every phone within a closure window.
template <typename T>
void Blender<T>::PhoneReach(double t_ms, size_t* lo, size_t* hi) const {
  const size_t n = order_.size();
  const double reach_after = std::max(max_window_ms_, CutoffMs(min_theta_before_));
  const double reach_before = std::max(max_window_ms_, CutoffMs(min_theta_after_));
  size_t h = cursor_;
  while (h < n && sorted_peak_ms_[h] - t_ms <= reach_after) ++h;
  size_t l = cursor_;
  while (l > 0 && t_ms - sorted_peak_ms_[l - 1] <= reach_before) --l;
  *lo = l;
  *hi = std::max(h, std::min(cursor_ + 1, n));
  if (cursor_ > 0) *lo = std::min(l, cursor_ - 1);
}

template <typename T>
T Blender<T>::Evaluate(double t_ms, std::vector<TermWeight>* weights) {
  using std::exp;
  scratch_.clear();
  max_log_ = -std::numeric_limits<double>::infinity();
  if (weights) weights->clear();
  if (layout_.stretches.empty()) {
    if (weights) weights->push_back({{TermKind::kLeadingSilence, 0}, 1.0});
    return terms_.silence.target;
  }

  AddSilenceTerms(t_ms);
  MoveCursor(t_ms);
  // The nearest phone on each side first, so that the bound starts tight.
  const size_t n = order_.size();
  if (cursor_ < n) AddPhoneTerm(order_[cursor_], t_ms);
  if (cursor_ > 0) AddPhoneTerm(order_[cursor_ - 1], t_ms);
  size_t lo = 0, hi = 0;
  PhoneReach(t_ms, &lo, &hi);
  if (cursor_ + 1 < hi) AddPhoneRange(cursor_ + 1, hi, t_ms);
  if (cursor_ > 0) AddPhoneRange(lo, cursor_ - 1, t_ms);

  ApplyClosureRules(t_ms);

  T numerator(0.0);
  T denominator(0.0);
  for (const Term& term : scratch_) {
    if (term.log_d_scalar < max_log_ - options_.prune_nats) continue;
    const T w = exp(term.log_d - max_log_);
    numerator = numerator + w * term.target;
    denominator = denominator + w;
  }
  if (weights) {
    const double total = ScalarPart(denominator);
    for (const Term& term : scratch_) {
      if (term.log_d_scalar < max_log_ - options_.prune_nats) continue;
      weights->push_back({term.id, std::exp(term.log_d_scalar - max_log_) / total});
    }
  }
  return numerator / denominator;
}

// The double path: the same terms and the same formulas, with the phones of the reach
// evaluated as one contiguous vectorised batch (fast_math.h) instead of term by term.
template <>
inline double Blender<double>::Evaluate(double t_ms, std::vector<TermWeight>* weights) {
  scratch_.clear();
  max_log_ = -std::numeric_limits<double>::infinity();
  if (weights) weights->clear();
  if (layout_.stretches.empty()) {
    if (weights) weights->push_back({{TermKind::kLeadingSilence, 0}, 1.0});
    return terms_.silence.target;
  }
  AddSilenceTerms(t_ms);
  MoveCursor(t_ms);

  auto log_d_at = [&](size_t j) {
    const double tau = sorted_peak_ms_[j] - t_ms;
    const double theta = tau >= 0.0 ? sorted_theta_before_[j] : sorted_theta_after_[j];
    return sorted_log_alpha_[j] - theta * fast::PowAbs(tau, c_);
  };
  const size_t n = order_.size();
  if (cursor_ < n) max_log_ = std::max(max_log_, log_d_at(cursor_));
  if (cursor_ > 0) max_log_ = std::max(max_log_, log_d_at(cursor_ - 1));
  size_t lo = 0, hi = 0;
  PhoneReach(t_ms, &lo, &hi);
  const size_t count = hi - lo;
  range_log_d_.resize(count);
  fast::LogDominanceAt(sorted_peak_ms_.data() + lo, t_ms, sorted_log_alpha_.data() + lo,
                       sorted_theta_before_.data() + lo, sorted_theta_after_.data() + lo, c_,
                       count, range_log_d_.data());
  for (size_t k = 0; k < count; ++k) max_log_ = std::max(max_log_, range_log_d_[k]);

  // Paper eq. 7 for closure phones within their window (see ApplyClosureRules).
  std::vector<std::pair<size_t, double>> replaced;
  for (int j : sorted_closure_) {
    const size_t pos = static_cast<size_t>(j);
    if (pos < lo || pos >= hi) continue;
    const VisemeTerms<double>& v = terms_.visemes[layout_.phones[order_[pos]].viseme_slot];
    const double tau = sorted_peak_ms_[pos] - t_ms;
    if (!(std::fabs(tau) < v.closure_window_ms)) continue;
    double others = 0.0;
    for (const Term& term : scratch_) others += std::exp(term.log_d_scalar - max_log_);
    for (size_t k = 0; k < count; ++k) {
      if (k != pos - lo) others += std::exp(range_log_d_[k] - max_log_);
    }
    if (!(others > 0.0)) continue;
    const double log_others = std::log(others) + max_log_;
    const double theta = tau >= 0.0 ? v.theta_before : v.theta_after;
    const double log_d = LogClosureDominance(std::fabs(tau), theta, v, c_, log_others);
    replaced.emplace_back(pos - lo, log_d);
  }
  for (const auto& [k, log_d] : replaced) {
    range_log_d_[k] = log_d;
    max_log_ = std::max(max_log_, log_d);
  }

  double numerator = 0.0;
  double denominator = fast::ExpShiftedSum(range_log_d_.data(), max_log_,
                                           sorted_target_.data() + lo, count, &numerator);
  for (const Term& term : scratch_) {
    const double w = std::exp(term.log_d_scalar - max_log_);
    numerator += w * term.target;
    denominator += w;
  }
  if (weights) {
    for (const Term& term : scratch_) {
      weights->push_back({term.id, std::exp(term.log_d_scalar - max_log_) / denominator});
    }
    for (size_t k = 0; k < count; ++k) {
      weights->push_back({{TermKind::kPhone, order_[lo + k]}, range_log_d_[k] / denominator});
    }
  }
  return numerator / denominator;
}

}  // namespace dvm::model
