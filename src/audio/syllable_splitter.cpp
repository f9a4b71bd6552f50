#include "audio/syllable_splitter.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dvm::audio {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr double kTinyPower = 1e-14;  // keeps log10 finite on digital silence
// How much quieter than an unvoiced stretch a dip after it must be to be a gap of its own.
constexpr double kGapBelowUnvoicedDb = 6.0;

double Power(double db) { return std::pow(10.0, db / 10.0); }
double Db(double power) { return 10.0 * std::log10(power + kTinyPower); }

size_t Ticks(double ms, double tick_ms) {
  return static_cast<size_t>(std::max(0L, std::lround(ms / tick_ms)));
}

// Centred moving average over ±half (clamped at the ends), by prefix sums.
std::vector<double> MovingAverage(const std::vector<double>& x, size_t half) {
  std::vector<double> prefix(x.size() + 1, 0.0);
  for (size_t i = 0; i < x.size(); ++i) prefix[i + 1] = prefix[i] + x[i];
  std::vector<double> out(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    const size_t a = i > half ? i - half : 0;
    const size_t b = std::min(x.size(), i + half + 1);
    out[i] = (prefix[b] - prefix[a]) / static_cast<double>(b - a);
  }
  return out;
}

// A band-pass biquad (RBJ cookbook, 0 dB peak gain) run over the whole clip.
std::vector<double> BandPowerPerBin(const AudioClip& clip, double centre_hz, size_t bin_samples) {
  const double w0 = 2.0 * M_PI * centre_hz / clip.sample_rate_hz;
  const double alpha = std::sin(w0) / (2.0 * std::sqrt(2.0));  // Q = √2: one octave wide
  const double a0 = 1.0 + alpha;
  const double b0 = alpha / a0, b2 = -alpha / a0;
  const double a1 = -2.0 * std::cos(w0) / a0, a2 = (1.0 - alpha) / a0;
  std::vector<double> power(clip.samples.size() / bin_samples, 0.0);
  double x1 = 0.0, x2 = 0.0, y1 = 0.0, y2 = 0.0;
  for (size_t i = 0; i < power.size() * bin_samples; ++i) {
    const double x = clip.samples[i];
    const double y = b0 * x + b2 * x2 - a1 * y1 - a2 * y2;
    x2 = x1;
    x1 = x;
    y2 = y1;
    y1 = y;
    power[i / bin_samples] += y * y;
  }
  for (double& p : power) p /= static_cast<double>(bin_samples);
  return power;
}

// The spectrum's shape per fine tick: each octave band's smoothed level minus the mean
// level of the bands, so that loudness alone does not count as change.
std::vector<std::vector<double>> BandShapes(const AudioClip& clip, const FeatureTrack& fine,
                                            size_t smoothing_ticks) {
  const size_t bin_samples = std::max<size_t>(1, static_cast<size_t>(std::lround(
                                                     fine.hop_ms * clip.sample_rate_hz / 1000.0)));
  std::vector<std::vector<double>> levels;
  for (double centre_hz : {250.0, 500.0, 1000.0, 2000.0, 4000.0}) {
    if (centre_hz * std::sqrt(2.0) > 0.45 * clip.sample_rate_hz) break;  // above Nyquist
    const std::vector<double> power = BandPowerPerBin(clip, centre_hz, bin_samples);
    if (power.empty()) break;
    // Each band over the fine window plus the smoothing, like the energy contour.
    const std::vector<double> smooth =
        MovingAverage(power, smoothing_ticks + Ticks(0.5 * fine.window_ms, fine.hop_ms));
    std::vector<double> level(fine.size());
    for (size_t j = 0; j < fine.size(); ++j) {
      const double bin = (fine.FrameTimeMs(j) - clip.start_ms) / fine.hop_ms - 0.5;
      const size_t b = std::min(smooth.size() - 1, static_cast<size_t>(std::max(0.0, std::round(bin))));
      level[j] = Db(smooth[b]);
    }
    levels.push_back(std::move(level));
  }
  std::vector<std::vector<double>> shapes(fine.size(), std::vector<double>(levels.size()));
  for (size_t j = 0; j < fine.size() && !levels.empty(); ++j) {
    double mean = 0.0;
    for (const auto& level : levels) mean += level[j];
    mean /= static_cast<double>(levels.size());
    for (size_t b = 0; b < levels.size(); ++b) shapes[j][b] = levels[b][j] - mean;
  }
  return shapes;
}

std::vector<double> Flux(const std::vector<std::vector<double>>& shapes, size_t lag) {
  std::vector<double> flux(shapes.size(), 0.0);
  for (size_t j = 0; j < shapes.size(); ++j) {
    const auto& before = shapes[j > lag ? j - lag : 0];
    const auto& after = shapes[std::min(shapes.size() - 1, j + lag)];
    double sum = 0.0;
    for (size_t b = 0; b < before.size(); ++b) sum += (after[b] - before[b]) * (after[b] - before[b]);
    flux[j] = before.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(before.size()));
  }
  return flux;
}

// Sets out[j] for the runs of at least min_ticks consecutive ticks with above(j).
template <typename Above>
void MarkRuns(size_t n, Above above, size_t min_ticks, std::vector<bool>& out) {
  for (size_t j = 0; j < n;) {
    size_t end = j;
    while (end < n && above(end)) ++end;
    if (end - j >= std::max<size_t>(1, min_ticks)) {
      std::fill(out.begin() + static_cast<long>(j), out.begin() + static_cast<long>(end), true);
    }
    j = end + 1;
  }
}

// Runs of at least min_ticks where the zero-crossing rate, averaged over ±half ticks
// (single ticks of a fricative dip below the threshold), reaches zcr_per_s.
std::vector<bool> Unvoiced(const FeatureTrack& fine, double zcr_per_s, size_t min_ticks, size_t half) {
  const std::vector<double> zcr = MovingAverage(fine.zcr_per_s, half);
  std::vector<bool> unvoiced(fine.size(), false);
  MarkRuns(fine.size(), [&](size_t j) { return zcr[j] >= zcr_per_s; }, min_ticks, unvoiced);
  return unvoiced;
}

// A weak fricative (x, f, h in a quiet recording) stays inside the zero-crossing dead
// band but still tilts the spectrum up: ticks whose tilt exceeds the vowels' median tilt
// (loud ticks, within 10 dB of the loudest, at a low zero-crossing rate) by
// frication_tilt_db, for unvoiced_min_ms, are unvoiced too, if frication_above_floor_db
// above the recording's floor (the 10th percentile of the energy).
void AddTiltedFrication(SplitContours& c, const FeatureTrack& fine, const SplitterOptions& o) {
  if (c.energy_db.empty()) return;
  const double loudest = *std::max_element(c.energy_db.begin(), c.energy_db.end());
  std::vector<double> vowel_tilts;
  for (size_t j = 0; j < c.tilt_db.size(); ++j) {
    if (c.energy_db[j] >= loudest - 10.0 && fine.zcr_per_s[j] < o.unvoiced_zcr_per_s) {
      vowel_tilts.push_back(c.tilt_db[j]);
    }
  }
  if (vowel_tilts.empty()) return;
  const double limit = Percentile(vowel_tilts, 50.0) + o.frication_tilt_db;
  // White noise tilts up as well: where a tail fades into it, that is no fricative.
  const double audible = Percentile(c.energy_db, 10.0) + o.frication_above_floor_db;
  MarkRuns(c.tilt_db.size(), [&](size_t j) { return c.tilt_db[j] >= limit && c.energy_db[j] >= audible; },
           Ticks(o.unvoiced_min_ms, c.tick_ms), c.unvoiced);
}

double MaxOver(const std::vector<double>& x, size_t a, size_t b) {  // [a, b]
  return *std::max_element(x.begin() + static_cast<long>(a), x.begin() + static_cast<long>(b) + 1);
}

// The syllable's most prominent energy peak: over its ticks p, the largest
// min(e[p] − lowest e in [a, p], e[p] − lowest e in [p, b)) — how far a local maximum
// stands above the lowest point on each side of it within the syllable. 0 when the
// energy only rises or only falls (the top of a slope is no peak). Only voiced ticks
// can be the peak: a fricative alone is no syllable.
struct Peak {
  double prominence_db = 0.0;
  double level_db = kNegInf;  // the energy there
};
Peak MostProminentPeak(const SplitContours& c, size_t a, size_t b, std::vector<double>& scratch) {
  const auto& e = c.energy_db;
  scratch.resize(b - a);
  double low = std::numeric_limits<double>::infinity();
  for (size_t t = b; t-- > a;) scratch[t - a] = low = std::min(low, e[t]);  // suffix minima
  Peak best;
  low = std::numeric_limits<double>::infinity();
  for (size_t t = a; t < b; ++t) {
    low = std::min(low, e[t]);
    const double prominence = std::min(e[t] - low, e[t] - scratch[t - a]);
    if (!c.unvoiced[t] && (prominence > best.prominence_db || best.level_db == kNegInf)) {
      best = {prominence, e[t]};
    }
  }
  return best;
}

// Scores for the cuts of one run and the syllables between them.
class RunScorer {
 public:
  RunScorer(const SplitContours& c, const SplitterOptions& o, TickSpan run, double mean_ms)
      : c_(c), o_(o), run_(run), mean_ms_(mean_ms), run_peak_db_(MaxOver(c.energy_db, run.on, run.off)) {}

  // The run's start, its candidate cuts in order, and one past its end.
  std::vector<size_t> Points() const {
    const size_t min_len = Ticks(o_.min_syllable_ms, c_.tick_ms);
    const size_t spacing = std::max<size_t>(1, Ticks(o_.candidate_spacing_ms, c_.tick_ms));
    std::vector<size_t> points{run_.on};
    const size_t after = Ticks(o_.after_unvoiced_ms, c_.tick_ms);
    size_t since_unvoiced = after + 1;  // ticks since the last unvoiced one
    double unvoiced_low_db = kNegInf;   // the quietest energy of that stretch
    for (size_t t = run_.on + 1; t + min_len <= run_.off + 1; ++t) {
      if (c_.unvoiced[t - 1]) {
        unvoiced_low_db = since_unvoiced == 0 ? std::min(unvoiced_low_db, c_.energy_db[t - 1]) : c_.energy_db[t - 1];
        since_unvoiced = 0;
      } else {
        ++since_unvoiced;
      }
      if (t < run_.on + min_len) continue;
      const bool unvoiced_start = c_.unvoiced[t] && !c_.unvoiced[t - 1];
      // A fricative is always followed by its vowel, whose onset rises out of it: the
      // valley and the spectral jump there are the fricative's own, cut at its start.
      // A gap clearly quieter than the stretch is not (the stretch was a high-pitched,
      // many-crossing vowel ending before a pause).
      const bool free = !c_.unvoiced[t] &&
                        (since_unvoiced > after || c_.energy_db[t] < unvoiced_low_db - kGapBelowUnvoicedDb);
      if (unvoiced_start || (free && (IsExtreme(c_.energy_db, t, spacing, -1) ||
                                      IsExtreme(c_.flux_db, t, spacing, +1)))) {
        points.push_back(t);
      }
    }
    points.push_back(run_.off + 1);
    return points;
  }

  // From the valley depth (an unvoiced stretch counts as one valley, measured at its
  // quietest tick) and the flux.
  double CutScore(size_t t) const {
    const auto& e = c_.energy_db;
    size_t valley = t;
    for (size_t j = t; j <= run_.off && c_.unvoiced[j]; ++j) {
      if (e[j] < e[valley]) valley = j;
    }
    const size_t reach = Ticks(o_.valley_reach_ms, c_.tick_ms);
    const double left = MaxOver(e, t > run_.on + reach ? t - reach : run_.on, t);
    const double right = MaxOver(e, valley, std::min(run_.off, valley + reach));
    double depth = std::min(left, right) - e[valley];
    if (depth < o_.min_valley_db) depth = 0.0;
    // Saturating: a 20 dB stop closure is no surer a boundary than a 6 dB nasal, and
    // an unbounded reward would pull syllables towards runs with many deep valleys.
    return o_.valley_weight * (1.0 - std::exp(-depth / o_.valley_scale_db)) +
           o_.flux_weight * (1.0 - std::exp(-c_.flux_db[t] / o_.flux_scale_db));
  }

  // The duration prior and the prominence penalty of the syllable [a, b).
  double SyllableScore(size_t a, size_t b) const {
    const double duration_ms = static_cast<double>(b - a) * c_.tick_ms;
    if (duration_ms < o_.min_syllable_ms) return kNegInf;
    const Peak peak = MostProminentPeak(c_, a, b, scratch_);
    const double z = std::log(duration_ms / mean_ms_) / o_.duration_sigma;
    const double missing_db = std::max(0.0, o_.min_prominence_db - peak.prominence_db);
    // A clear peak is a syllable however quiet (a whispered ti3); a vague one that is
    // also quiet is a fading tail or an aspiration.
    const double quiet_db =
        missing_db > 0.0 ? std::max(0.0, run_peak_db_ - o_.loudness_range_db - peak.level_db) : 0.0;
    return -o_.duration_weight * 0.5 * z * z - o_.prominence_weight * missing_db -
           o_.loudness_weight * quiet_db;
  }

 private:
  // t is the strict first minimum (sign −1) or maximum (+1) of x within ±spacing in the run.
  bool IsExtreme(const std::vector<double>& x, size_t t, size_t spacing, int sign) const {
    const size_t a = t > run_.on + spacing ? t - spacing : run_.on;
    const size_t b = std::min(run_.off, t + spacing);
    for (size_t j = a; j <= b; ++j) {
      const double d = sign * (x[j] - x[t]);
      if (d > 0.0 || (d == 0.0 && j < t)) return false;
    }
    return true;
  }

  const SplitContours& c_;
  const SplitterOptions& o_;
  TickSpan run_;
  double mean_ms_;
  double run_peak_db_;
  mutable std::vector<double> scratch_;
};

// The DP of one run: best[k] on entry is the best score with k syllables before the run;
// on return, with k syllables up to its end. from[j][k] records the previous point.
struct RunTable {
  std::vector<size_t> points;
  std::vector<std::vector<long>> from;
};

RunTable SolveRun(const RunScorer& scorer, std::vector<size_t> points, size_t max_ticks,
                  std::vector<double>& best) {
  const size_t n = best.size();
  RunTable table{std::move(points), {}};
  const auto& p = table.points;
  std::vector<double> cut(p.size(), 0.0);
  for (size_t j = 1; j + 1 < p.size(); ++j) cut[j] = scorer.CutScore(p[j]);
  std::vector<std::vector<double>> f(p.size(), std::vector<double>(n, kNegInf));
  table.from.assign(p.size(), std::vector<long>(n, -1));
  f[0] = best;
  for (size_t j = 1; j < p.size(); ++j) {
    for (size_t l = j; l-- > 0;) {
      // The run's start is always tried: a run may be one long syllable.
      if (p[j] - p[l] > max_ticks && l > 0) continue;
      const double syllable = scorer.SyllableScore(p[l], p[j]);
      if (syllable == kNegInf) continue;
      for (size_t k = 1; k < n; ++k) {
        if (f[l][k - 1] == kNegInf) continue;
        const double total = f[l][k - 1] + syllable + cut[l];
        if (total > f[j][k]) {
          f[j][k] = total;
          table.from[j][k] = static_cast<long>(l);
        }
      }
    }
  }
  best = f.back();
  return table;
}

// The zero-crossing rate rises only once a fricative has drowned the voicing out; the
// fricative itself begins where the spectral tilt starts to climb from the vowel's. A
// cut at an unvoiced stretch's start moves back to where the tilt has made
// frication_onset_fraction of its climb (from its lowest within frication_lookback_ms),
// when it climbs by frication_min_rise_db at least; never before `limit`.
size_t FricationOnset(const SplitContours& c, size_t cut, size_t limit, const SplitterOptions& o) {
  // The DP may have taken an energy valley or flux peak a few ticks before the stretch.
  const size_t spacing = Ticks(o.candidate_spacing_ms, c.tick_ms);
  size_t start = cut;
  while (start < c.unvoiced.size() && start < cut + spacing && !c.unvoiced[start]) ++start;
  if (start >= c.unvoiced.size() || !c.unvoiced[start] || start == 0 || c.unvoiced[start - 1]) return cut;
  cut = start;
  const size_t reach = Ticks(o.frication_lookback_ms, c.tick_ms);
  const size_t from = std::max(limit, cut > reach ? cut - reach : 0);
  // The lowest tilt on the monotone climb back from the cut (2 dB for tick jitter). The
  // climb ends at a gap quieter than the fricative: beyond it a fading tail tilts up too.
  size_t low = cut;
  for (size_t j = cut; j > from && c.tilt_db[j - 1] <= c.tilt_db[low] + 2.0 &&
                       c.energy_db[j - 1] >= c.energy_db[cut] - kGapBelowUnvoicedDb;
       --j) {
    if (c.tilt_db[j - 1] < c.tilt_db[low]) low = j - 1;
  }
  const double rise = c.tilt_db[cut] - c.tilt_db[low];
  if (rise < o.frication_min_rise_db) return cut;
  size_t onset = cut;
  while (onset > low && c.tilt_db[onset - 1] >= c.tilt_db[low] + o.frication_onset_fraction * rise) --onset;
  return onset;
}

}  // namespace

bool SplitterOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* message) {
    if (why) *why = message;
    return false;
  };
  if (!(smoothing_ms >= 0.0 && valley_reach_ms > 0.0 && flux_lag_ms > 0.0 && candidate_spacing_ms > 0.0)) {
    return fail("splitter: smoothing >= 0, valley reach, flux lag and candidate spacing > 0");
  }
  if (!(valley_scale_db > 0.0 && flux_scale_db > 0.0)) return fail("splitter: scales must be positive");
  if (!(frication_lookback_ms >= 0.0 && frication_min_rise_db >= 0.0 && frication_tilt_db > 0.0 &&
        frication_above_floor_db >= 0.0 &&
        frication_onset_fraction >= 0.0 &&
        frication_onset_fraction <= 1.0)) {
    return fail("splitter: frication lookback and rise >= 0, tilt > 0, onset fraction in [0, 1]");
  }
  if (!(valley_weight >= 0.0 && flux_weight >= 0.0 && duration_weight >= 0.0 && prominence_weight >= 0.0 &&
        loudness_weight >= 0.0 && min_valley_db >= 0.0)) {
    return fail("splitter: weights and min_valley_db must be zero or positive");
  }
  if (!(unvoiced_zcr_per_s > 0.0 && unvoiced_min_ms >= 0.0 && after_unvoiced_ms >= 0.0 &&
        min_syllable_ms > 0.0 && duration_sigma > 0.0)) {
    return fail("splitter: zero-crossing threshold, min syllable and duration sigma must be positive");
  }
  return true;
}

SplitContours ComputeSplitContours(const AudioClip& clip, const FeatureTrack& fine,
                                   const SplitterOptions& options) {
  SplitContours c;
  c.tick_ms = fine.hop_ms;
  const size_t half = Ticks(options.smoothing_ms, fine.hop_ms);
  std::vector<double> power(fine.size());
  for (size_t j = 0; j < fine.size(); ++j) power[j] = Power(fine.log_energy_db[j]);
  c.energy_db = MovingAverage(power, half);
  for (double& e : c.energy_db) e = Db(e);
  const std::vector<std::vector<double>> shapes = BandShapes(clip, fine, half);
  c.flux_db = Flux(shapes, Ticks(options.flux_lag_ms, fine.hop_ms));
  c.tilt_db.assign(fine.size(), 0.0);
  for (size_t j = 0; j < shapes.size(); ++j) {
    if (shapes[j].size() >= 2) c.tilt_db[j] = shapes[j].back() - shapes[j].front();
  }
  c.unvoiced = Unvoiced(fine, options.unvoiced_zcr_per_s, Ticks(options.unvoiced_min_ms, fine.hop_ms), half);
  AddTiltedFrication(c, fine, options);
  return c;
}

std::vector<TickSpan> SplitSpans(const SplitContours& contours, const std::vector<TickSpan>& runs,
                                 size_t count, const SplitterOptions& options) {
  if (count < runs.size() || runs.empty()) return {};
  if (count == runs.size()) return runs;
  double speech_ms = 0.0;
  for (const TickSpan& r : runs) speech_ms += static_cast<double>(r.off + 1 - r.on) * contours.tick_ms;
  const double mean_ms = speech_ms / static_cast<double>(count);
  // Longer syllables than this are not looked for (it bounds the work on long runs).
  const size_t max_ticks = Ticks(std::max(600.0, 4.0 * mean_ms), contours.tick_ms);
  std::vector<double> best(count, kNegInf);
  best.insert(best.begin(), 0.0);  // no syllables before the first run
  std::vector<RunTable> tables;
  for (const TickSpan& run : runs) {
    const RunScorer scorer(contours, options, run, mean_ms);
    tables.push_back(SolveRun(scorer, scorer.Points(), max_ticks, best));
  }
  if (best[count] == kNegInf) return {};
  std::vector<TickSpan> syllables;
  size_t k = count;
  for (size_t r = tables.size(); r-- > 0;) {
    const RunTable& t = tables[r];
    for (size_t j = t.points.size() - 1; j > 0;) {
      const size_t l = static_cast<size_t>(t.from[j][k]);
      syllables.push_back({t.points[l], t.points[j] - 1});
      j = l;
      --k;
    }
  }
  std::reverse(syllables.begin(), syllables.end());
  const size_t min_len = Ticks(options.min_syllable_ms, contours.tick_ms);
  for (size_t i = 1; i < syllables.size(); ++i) {
    if (syllables[i].on != syllables[i - 1].off + 1) continue;  // a pause, not a cut
    const size_t on = FricationOnset(contours, syllables[i].on, syllables[i - 1].on + min_len, options);
    syllables[i].on = on;
    syllables[i - 1].off = on - 1;
  }
  return syllables;
}

double SplitScore(const SplitContours& contours, const std::vector<TickSpan>& runs,
                  const std::vector<TickSpan>& syllables, const SplitterOptions& options) {
  double speech_ms = 0.0;
  for (const TickSpan& r : runs) speech_ms += static_cast<double>(r.off + 1 - r.on) * contours.tick_ms;
  const double mean_ms = speech_ms / static_cast<double>(syllables.size());
  double total = 0.0;
  for (const TickSpan& s : syllables) {
    const auto run = std::find_if(runs.begin(), runs.end(),
                                  [&](const TickSpan& r) { return r.on <= s.on && s.off <= r.off; });
    if (run == runs.end()) return kNegInf;
    const RunScorer scorer(contours, options, *run, mean_ms);
    total += scorer.SyllableScore(s.on, s.off + 1);
    if (s.on != run->on) total += scorer.CutScore(s.on);
  }
  return total;
}

double PeakProminenceDb(const SplitContours& contours, TickSpan s) {
  std::vector<double> scratch;
  return MostProminentPeak(contours, s.on, s.off + 1, scratch).prominence_db;
}

}  // namespace dvm::audio
