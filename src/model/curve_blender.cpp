#include "model/curve_blender.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "model/fast_math.h"

namespace dvm::model {
namespace {

// Samples per chunk (64 at 100 fps = 0.64 s), chosen by bench_synth among 32…256.
constexpr size_t kChunk = 64;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct SortedPhone {
  double peak_ms;
  const VisemeTerms<double>* terms;
};

// Distance beyond which log α − θ·d^c < floor.
double Reach(double log_alpha, double theta, double c, double floor) {
  const double room = log_alpha - floor;
  if (room <= 0.0) return 0.0;
  return c == 1.0 ? room / theta : std::pow(room / theta, 1.0 / c);
}

class ChunkRows {
 public:
  double* Add(double target, int closure_phone) {
    if ((count_ + 1) * kChunk > values_.size()) values_.resize((count_ + 8) * kChunk);
    targets_.resize(count_ + 1);
    closure_.resize(count_ + 1);
    targets_[count_] = target;
    closure_[count_] = closure_phone;
    ++count_;
    return Row(count_ - 1);
  }
  double* Row(size_t r) { return values_.data() + r * kChunk; }
  size_t size() const { return count_; }
  double target(size_t r) const { return targets_[r]; }
  int closure(size_t r) const { return closure_[r]; }
  void Clear() { count_ = 0; }

 private:
  std::vector<double> values_, targets_;
  std::vector<int> closure_;
  size_t count_ = 0;
};

}  // namespace

void BlendCurve(const UtteranceLayout& layout, const ParameterTerms<double>& terms,
                const std::vector<double>& times_ms, std::vector<double>* out,
                BlendOptions options) {
  const size_t n = times_ms.size();
  out->assign(n, terms.silence.target);
  if (layout.stretches.empty() || n == 0) return;
  for (size_t i = 1; i < n; ++i) {
    if (times_ms[i] < times_ms[i - 1]) throw std::invalid_argument("sample times must not decrease");
  }
  const double c = terms.exponent_c;
  const SilenceTerms<double>& s = terms.silence;

  std::vector<SortedPhone> phones;
  double max_log_alpha = -kInf, min_theta_before = kInf, min_theta_after = kInf, max_window = 0;
  for (const LayoutPhone& p : layout.phones) {
    const VisemeTerms<double>& v = terms.visemes[p.viseme_slot];
    phones.push_back({p.centre_ms + v.offset_ms, &v});
    max_log_alpha = std::max(max_log_alpha, v.log_alpha);
    min_theta_before = std::min(min_theta_before, v.theta_before);
    min_theta_after = std::min(min_theta_after, v.theta_after);
    if (v.has_closure) max_window = std::max(max_window, v.closure_window_ms);
  }
  std::stable_sort(phones.begin(), phones.end(),
                   [](const SortedPhone& a, const SortedPhone& b) { return a.peak_ms < b.peak_ms; });
  std::vector<double> peaks(phones.size());
  for (size_t j = 0; j < phones.size(); ++j) peaks[j] = phones[j].peak_ms;
  const auto& stretches = layout.stretches;
  const size_t pauses = stretches.size() - 1;
  const double first_left_centre = stretches.front().onset_ms + s.left_offset_ms;
  const double last_right_centre = stretches.back().offset_ms + s.right_offset_ms;

  ChunkRows rows;
  std::vector<double> max_log(kChunk), num(kChunk), den(kChunk), scratch(kChunk);
  std::vector<char> pause_added(pauses, 0);
  for (size_t i0 = 0; i0 < n; i0 += kChunk) {
    const size_t k_count = std::min(kChunk, n - i0);
    const double* t = times_ms.data() + i0;
    const double t_first = t[0], t_last = t[k_count - 1];
    rows.Clear();
    std::fill(max_log.begin(), max_log.end(), -kInf);

    // With skip_below finite, a phone is left out when its own bound at the chunk's nearest
    // sample lies below it (and no closure window reaches the chunk).
    auto add_phones = [&](size_t lo, size_t hi, double skip_below) {
      for (size_t j = lo; j < hi; ++j) {
        const VisemeTerms<double>& v = *phones[j].terms;
        const double peak = phones[j].peak_ms;
        const double d = peak < t_first ? t_first - peak : (peak > t_last ? peak - t_last : 0.0);
        const double theta = peak < t_first ? v.theta_after : v.theta_before;
        if (!(v.has_closure && d < v.closure_window_ms) &&
            v.log_alpha - theta * fast::PowAbs(d, c) < skip_below) {
          continue;
        }
        double* row = rows.Add(v.target, v.has_closure ? static_cast<int>(j) : -1);
        fast::PhoneRow(phones[j].peak_ms, v.log_alpha, v.theta_before, v.theta_after, c, t,
                       k_count, row);
        fast::MaxInto(max_log.data(), row, k_count);
      }
    };
    // Pause j = min(right term of offset j, left term of onset j + 1).
    auto add_pause = [&](size_t j) {
      double* row = rows.Add(s.target, -1);
      fast::SilenceRow(stretches[j].offset_ms + s.right_offset_ms, s.right_log_alpha,
                       s.right_theta, c, false, t, k_count, row);
      fast::SilenceRow(stretches[j + 1].onset_ms + s.left_offset_ms, s.left_log_alpha,
                       s.left_theta, c, true, t, k_count, scratch.data());
      fast::MinInto(row, scratch.data(), k_count);
      fast::MaxInto(max_log.data(), row, k_count);
      pause_added[j] = 1;
    };
    auto add_silence = [&](double centre, bool left) {
      double* row = rows.Add(s.target, -1);
      fast::SilenceRow(centre, left ? s.left_log_alpha : s.right_log_alpha,
                       left ? s.left_theta : s.right_theta, c, left, t, k_count, row);
      fast::MaxInto(max_log.data(), row, k_count);
    };
    // The pauses whose span [offset + r − before, onset + l + after] meets [from, to].
    auto pause_range = [&](double from, double to, double before, double after, size_t* lo, size_t* hi) {
      size_t j = static_cast<size_t>(
          std::lower_bound(stretches.begin(), stretches.end() - 1, from,
                           [&](const SpeechStretch& st, double x) { return st.onset_ms < x; }) -
          stretches.begin());
      j = j > 0 ? j - 1 : 0;
      while (j > 0 && stretches[j].onset_ms + s.left_offset_ms + after >= from) --j;
      *lo = j;
      while (j < pauses && stretches[j].offset_ms + s.right_offset_ms - before <= to) ++j;
      *hi = j;
    };

    // First the terms near the chunk: they give a floor under the largest term of every
    // sample. Then whatever the bound cannot rule out against that floor.
    constexpr double kNearMs = 300.0;
    const size_t near_lo = static_cast<size_t>(
        std::lower_bound(peaks.begin(), peaks.end(), t_first - kNearMs) - peaks.begin());
    const size_t near_hi = static_cast<size_t>(
        std::upper_bound(peaks.begin(), peaks.end(), t_last + kNearMs) - peaks.begin());
    add_phones(near_lo, near_hi, -kInf);
    size_t pause_lo = 0, pause_hi = 0;
    if (pauses > 0) {
      pause_range(t_first - kNearMs, t_last + kNearMs, 0.0, 0.0, &pause_lo, &pause_hi);
      for (size_t j = pause_lo; j < pause_hi; ++j) {
        if (stretches[j].offset_ms <= t_last + kNearMs && stretches[j + 1].onset_ms >= t_first - kNearMs) add_pause(j);
      }
    }
    const bool lead_near = t_first < stretches.front().onset_ms + kNearMs;
    const bool trail_near = t_last > stretches.back().offset_ms - kNearMs;
    if (lead_near) add_silence(first_left_centre, true);
    if (trail_near) add_silence(last_right_centre, false);

    double floor = kInf;
    for (size_t k = 0; k < k_count; ++k) floor = std::min(floor, max_log[k]);
    floor -= options.prune_nats;

    if (!phones.empty()) {
      const double before = std::max(max_window, Reach(max_log_alpha, min_theta_after, c, floor));
      const double after = std::max(max_window, Reach(max_log_alpha, min_theta_before, c, floor));
      const size_t lo = static_cast<size_t>(
          std::lower_bound(peaks.begin(), peaks.end(), t_first - before) - peaks.begin());
      const size_t hi = static_cast<size_t>(
          std::upper_bound(peaks.begin(), peaks.end(), t_last + after) - peaks.begin());
      add_phones(lo, std::min(near_lo, hi), floor);
      add_phones(std::max(near_hi, lo), hi, floor);
    }
    // Before its right centre a pause is below its (decaying) right term, after its left
    // centre below its left term; the leading and trailing silences likewise.
    const double right_reach = Reach(s.right_log_alpha, s.right_theta, c, floor);
    const double left_reach = Reach(s.left_log_alpha, s.left_theta, c, floor);
    if (pauses > 0) {
      size_t lo = 0, hi = 0;
      pause_range(t_first, t_last, right_reach, left_reach, &lo, &hi);
      for (size_t j = lo; j < hi; ++j) {
        if (!pause_added[j] && stretches[j + 1].onset_ms + s.left_offset_ms + left_reach >= t_first) add_pause(j);
      }
      for (size_t j = std::min(lo, pause_lo); j < std::max(hi, pause_hi); ++j) pause_added[j] = 0;
    }
    if (!lead_near && first_left_centre + left_reach >= t_first) add_silence(first_left_centre, true);
    if (!trail_near && last_right_centre - right_reach <= t_last) add_silence(last_right_centre, false);

    // Paper eq. 7 where a closure phone's window covers a sample (dominance.h).
    struct Replacement {
      size_t row, k;
      double log_d;
    };
    std::vector<Replacement> replaced;
    for (size_t r = 0; r < rows.size(); ++r) {
      if (rows.closure(r) < 0) continue;
      const SortedPhone& phone = phones[static_cast<size_t>(rows.closure(r))];
      const VisemeTerms<double>& v = *phone.terms;
      for (size_t k = 0; k < k_count; ++k) {
        const double tau = phone.peak_ms - t[k];
        if (!(std::fabs(tau) < v.closure_window_ms)) continue;
        double others = 0.0;
        for (size_t q = 0; q < rows.size(); ++q) {
          if (q != r) others += std::exp(rows.Row(q)[k] - max_log[k]);
        }
        if (!(others > 0.0)) continue;
        const double theta = tau >= 0.0 ? v.theta_before : v.theta_after;
        replaced.push_back({r, k, LogClosureDominance(std::fabs(tau), theta, v, c,
                                                      std::log(others) + max_log[k])});
      }
    }
    for (const Replacement& rep : replaced) {
      rows.Row(rep.row)[rep.k] = rep.log_d;
      max_log[rep.k] = std::max(max_log[rep.k], rep.log_d);
    }

    std::fill(num.begin(), num.end(), 0.0);
    std::fill(den.begin(), den.end(), 0.0);
    for (size_t r = 0; r < rows.size(); ++r) {
      fast::AccumulateRow(rows.Row(r), max_log.data(), rows.target(r), k_count, num.data(), den.data());
    }
    for (size_t k = 0; k < k_count; ++k) (*out)[i0 + k] = num[k] / den[k];
  }
}

}  // namespace dvm::model
