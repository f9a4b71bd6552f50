#include "audio/energy_segmenter.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace dvm::audio {
namespace {

double Power(double db) { return std::pow(10.0, db / 10.0); }

// Scratch space for percentiles, kept from call to call (see ComputeFeatures).
std::vector<double>& Scratch(size_t capacity) {
  thread_local std::vector<double> scratch;
  scratch.clear();
  scratch.reserve(capacity);
  return scratch;
}
double Db(double power) { return 10.0 * std::log10(std::max(power, Power(kEnergyFloorDb))); }

// A syllable on the fine track, as tick indices [on, off] (inclusive).
struct Span {
  size_t on = 0;
  size_t off = 0;
};

// Frame runs of the coarse track above ITU, grown while above ITL. Short pauses and short
// sounds are judged later, on the refined boundaries.
std::vector<Span> CoarseCandidates(const FeatureTrack& track, double itu, double itl) {
  const auto& e = track.log_energy_db;
  std::vector<Span> spans;
  for (size_t k = 0; k < e.size(); ++k) {
    if (e[k] < itu) continue;
    size_t a = k, b = k;
    while (a > 0 && e[a - 1] >= itl) --a;
    while (b + 1 < e.size() && e[b + 1] >= itl) ++b;
    if (!spans.empty() && a <= spans.back().off + 1) {
      spans.back().off = std::max(spans.back().off, b);
    } else {
      spans.push_back({a, b});
    }
    k = b;
  }
  return spans;
}

// Fine ticks away (by 100 ms) from every candidate: what the noise looks like.
std::vector<bool> NoiseTicks(const Features& features, const std::vector<Span>& coarse) {
  const FeatureTrack& fine = features.fine;
  const FeatureTrack& track = features.track;
  std::vector<bool> noise(fine.size(), true);
  for (const Span& s : coarse) {
    const size_t a = fine.NearestFrame(track.FrameTimeMs(s.on) - 100.0);
    const size_t b = fine.NearestFrame(track.FrameTimeMs(s.off) + 100.0);
    for (size_t j = a; j <= b; ++j) noise[j] = false;
  }
  return noise;
}

// Mean power of the noise ticks: the noise to subtract.
double NoisePower(const std::vector<double>& energy_db, const std::vector<bool>& noise) {
  double total = 0.0;
  size_t count = 0;
  for (size_t j = 0; j < energy_db.size(); ++j) {
    if (!noise[j]) continue;
    total += Power(energy_db[j]);
    ++count;
  }
  if (count >= 50) return total / static_cast<double>(count);
  std::vector<double>& copy = Scratch(energy_db.size());
  copy.assign(energy_db.begin(), energy_db.end());
  return Power(PercentileInPlace(copy, 10.0));
}

// One energy track with the noise subtracted (power domain), smoothed, and the level
// the noise alone reaches.
struct CleanedTrack {
  std::vector<double> speech;  // max(power - noise power, 0)
  std::vector<double> smooth;  // centred moving average of speech
  double noise_power = 0.0;
  double limit = 0.0;          // detection limit

  CleanedTrack(const std::vector<double>& energy_db, const std::vector<bool>& noise_ticks,
               size_t half_window, double margin) {
    noise_power = NoisePower(energy_db, noise_ticks);
    speech.resize(energy_db.size());
    for (size_t j = 0; j < energy_db.size(); ++j) {
      speech[j] = std::max(Power(energy_db[j]) - noise_power, 0.0);
    }
    // Creaky tails and fricatives flicker around the boundary level from one millisecond
    // to the next; their average does not.
    smooth.resize(speech.size());
    double sum = 0.0;
    size_t a = 0, b = 0;  // the window is [a, b)
    for (size_t j = 0; j < speech.size(); ++j) {
      const size_t want_a = j > half_window ? j - half_window : 0;
      const size_t want_b = std::min(speech.size(), j + half_window + 1);
      while (b < want_b) sum += speech[b++];
      while (a < want_a) sum -= speech[a++];
      smooth[j] = std::max(sum, 0.0) / static_cast<double>(b - a);
    }
    // Above what the noise alone reaches (the 99.5th percentile of the smoothed track
    // away from speech), and at least margin × the noise power.
    std::vector<double>& excursions = Scratch(smooth.size());
    for (size_t j = 0; j < smooth.size(); ++j) {
      if (noise_ticks[j]) excursions.push_back(smooth[j]);
    }
    limit = margin * noise_power;
    if (excursions.size() >= 50) limit = std::max(limit, PercentileInPlace(excursions, 99.5));
  }
};

class Placer {
 public:
  Placer(const Features& features, const SegmenterOptions& options,
         const std::vector<bool>& noise_ticks)
      : fine_(features.fine),
        options_(options),
        energy_(fine_.log_energy_db, noise_ticks, Ticks(0.5 * options.boundary_smoothing_ms),
                options.detection_margin),
        frication_(fine_.diff_energy_db, noise_ticks, Ticks(0.5 * options.boundary_smoothing_ms),
                   options.detection_margin),
        speech_(energy_.speech),
        smooth_(energy_.smooth) {}

  double noise_power() const { return energy_.noise_power; }

  size_t Tick(double time_ms) const { return fine_.NearestFrame(time_ms); }
  double Time(size_t j) const { return fine_.FrameTimeMs(j); }
  size_t Ticks(double ms) const { return static_cast<size_t>(std::lround(ms / fine_.hop_ms)); }

  size_t PeakTick(size_t from, size_t to) const {
    return static_cast<size_t>(std::max_element(speech_.begin() + static_cast<long>(from),
                                                speech_.begin() + static_cast<long>(to) + 1) -
                               speech_.begin());
  }

  // The syllable's extent: from its first and last loud ticks [first, last] outwards
  // while the smoothed noise-subtracted energy stays above the boundary level (dips
  // shorter than boundary_bridge_ms are crossed), within [lo, hi]; then inwards to the
  // outermost ticks whose own energy reaches the level, which undoes the smoothing's
  // spread at sharp edges.
  Span Grow(size_t first, size_t last, size_t lo, size_t hi) const {
    const size_t peak = PeakTick(first, last);
    const double level = Level(energy_, peak);
    Span s{first, last};
    while (s.on < peak && smooth_[s.on] < level) ++s.on;
    while (s.off > peak && smooth_[s.off] < level) --s.off;
    s.on = Walk(energy_, level, s.on, -1, lo, options_.boundary_bridge_ms);
    s.off = Walk(energy_, level, s.off, +1, hi, options_.boundary_bridge_ms);
    while (s.on < peak && speech_[s.on] < level) ++s.on;
    while (s.off > peak && speech_[s.off] < level) --s.off;
    return s;
  }

  // Frication that low-frequency noise hides from the full-band energy still stands out
  // in the first difference's energy: where the energy boundary was set by the noise
  // rather than by boundary_drop_db, the onset moves back over it (the same rule on that
  // track), at most zcr_lookback_ms.
  size_t ExtendByFrication(Span s, size_t lo) const {
    const size_t peak = PeakTick(s.on, s.off);
    if (Level(energy_, peak) > energy_.limit) return s.on;
    const auto& f = frication_.speech;
    const size_t fpeak = static_cast<size_t>(
        std::max_element(f.begin() + static_cast<long>(s.on), f.begin() + static_cast<long>(s.off) + 1) -
        f.begin());
    // Twice the noise's reach and no bridging: noise must not chain its excursions.
    const double level = std::max(Level(frication_, fpeak), 2.0 * frication_.limit);
    const size_t reach = Ticks(options_.zcr_lookback_ms);
    const size_t limit = s.on > lo + reach ? s.on - reach : lo;
    if (frication_.smooth[s.on] < level) return s.on;
    size_t on = Walk(frication_, level, s.on, -1, limit, 0.0);
    while (on < s.on && f[on] < level) ++on;
    return on;
  }

  // Moves the onset back over a run of unvoiced-like zero crossings.
  size_t ExtendByZcr(size_t on, size_t lo, double zcr_threshold) const {
    const size_t reach = Ticks(options_.zcr_lookback_ms);
    const size_t limit = on > lo + reach ? on - reach : lo;
    const size_t gap_allowed = Ticks(options_.boundary_bridge_ms);
    size_t earliest = on, gap = 0, run = 0;
    for (size_t j = on; j > limit; --j) {
      if (fine_.zcr_per_s[j - 1] >= zcr_threshold) {
        earliest = j - 1;
        ++run;
        gap = 0;
      } else if (++gap > gap_allowed) {
        break;
      }
    }
    return run >= Ticks(options_.zcr_min_run_ms) ? earliest : on;
  }

  SyllableCut Cut(Span s) const {
    const size_t peak = PeakTick(s.on, s.off);
    const double peak_db = fine_.log_energy_db[peak];
    const size_t need = std::max<size_t>(1, Ticks(options_.nucleus_min_ms));
    size_t nucleus = peak;
    size_t run = 0;
    for (size_t j = s.on; j <= s.off; ++j) {
      const bool voiced = fine_.log_energy_db[j] >= peak_db - options_.nucleus_drop_db &&
                          fine_.zcr_per_s[j] <= options_.voiced_zcr_per_s;
      run = voiced ? run + 1 : 0;
      if (run >= need || (voiced && j == peak)) {
        nucleus = j + 1 - run;
        break;
      }
    }
    SyllableCut cut;
    cut.start_ms = Time(s.on);
    cut.end_ms = Time(s.off);
    cut.final_start_ms = std::min(Time(nucleus), cut.end_ms);
    if (cut.final_start_ms - cut.start_ms < options_.min_initial_ms) cut.final_start_ms = cut.start_ms;
    cut.peak_ms = Time(peak);
    cut.peak_db = peak_db;
    return cut;
  }

  // A voiced initial (m, n, l, r …) has no unvoiced stretch to end: its murmur rises
  // into the vowel, which starts where the smoothed energy first comes within
  // sonorant_drop_db of the syllable's smoothed peak.
  double VowelReachedMs(Span s) const {
    const auto& smooth = energy_.smooth;
    const size_t peak = static_cast<size_t>(
        std::max_element(smooth.begin() + static_cast<long>(s.on), smooth.begin() + static_cast<long>(s.off) + 1) -
        smooth.begin());
    const double level = smooth[peak] * Power(-options_.sonorant_drop_db);
    size_t j = s.on;
    while (j < peak && smooth[j] < level) ++j;
    return Time(j);
  }

  const FeatureTrack& fine() const { return fine_; }

 private:
  const FeatureTrack& fine_;
  const SegmenterOptions& options_;
  double Level(const CleanedTrack& track, size_t peak) const {
    return std::max({track.speech[peak] * Power(-options_.boundary_drop_db), track.limit,
                     Power(kEnergyFloorDb + 10.0)});
  }

  // Outwards from `from` (step ±1, up to `limit`) while the smoothed track stays above
  // level, crossing dips shorter than bridge_ms when 5 ms clearly above it follow.
  size_t Walk(const CleanedTrack& track, double level, size_t from, long step, size_t limit,
              double bridge_ms) const {
    const size_t bridge = Ticks(bridge_ms);
    const size_t confirm = std::max<size_t>(1, Ticks(5.0));
    // Beyond a dip only what is clearly not noise counts: noise excursions sit just
    // above the detection limit and would chain across a pause.
    const double resume = std::max(level, 2.0 * track.limit);
    size_t best = from, gap = 0, run = 0;
    for (size_t j = from; j != limit;) {
      j = static_cast<size_t>(static_cast<long>(j) + step);
      if (track.smooth[j] >= (gap == 0 ? level : resume)) {
        ++run;
        if (gap == 0 || run >= confirm) {
          best = j;
          gap = 0;
        }
      } else {
        run = 0;
        if (++gap > bridge) break;
      }
    }
    return best;
  }

  CleanedTrack energy_;
  CleanedTrack frication_;  // the first difference's energy
  const std::vector<double>& speech_;
  const std::vector<double>& smooth_;
};

// The rate silence itself crosses at: a threshold below it would take noise for frication.
double SilenceZcrThreshold(const FeatureTrack& fine, const std::vector<Span>& spans,
                           double floor_per_s) {
  std::vector<double>& silent = Scratch(fine.size());
  size_t j = 0;
  for (const Span& s : spans) {
    for (; j < s.on && j < fine.size(); ++j) silent.push_back(fine.zcr_per_s[j]);
    j = s.off + 1;
  }
  for (; j < fine.size(); ++j) silent.push_back(fine.zcr_per_s[j]);
  if (silent.size() < 50) return floor_per_s;
  return std::max(floor_per_s, PercentileInPlace(silent, 95.0) * 1.5);
}

// Candidate syllables as fine-track spans; fills everything of `result` but syllables.
std::vector<Span> Detect(const AudioClip& clip, const SegmenterOptions& options,
                         Segmentation& result, std::unique_ptr<Placer>& placer_out) {
  result.features = ComputeFeatures(clip, options.features);
  const Features& features = result.features;
  const FeatureTrack& track = features.track;
  if (track.size() == 0 || features.fine.size() < 2) return {};

  const double peak_db = *std::max_element(track.log_energy_db.begin(), track.log_energy_db.end());
  result.noise_floor_db = features.noise_floor_db;
  result.upper_threshold_db =
      std::max(features.noise_floor_db + options.upper_threshold_db, peak_db - options.max_range_db);
  result.lower_threshold_db = result.upper_threshold_db -
                              (options.upper_threshold_db - options.lower_threshold_db);
  const std::vector<Span> coarse =
      CoarseCandidates(track, result.upper_threshold_db, result.lower_threshold_db);
  const std::vector<bool> noise_ticks = NoiseTicks(features, coarse);
  placer_out = std::make_unique<Placer>(features, options, noise_ticks);
  result.noise_power_db = Db(placer_out->noise_power());
  const Placer& placer = *placer_out;
  // Each candidate as fine ticks: its loud part (frames above ITU) and its whole extent.
  std::vector<Span> loud, fine_coarse;
  for (const Span& s : coarse) {
    size_t u1 = s.on, u2 = s.off;
    while (track.log_energy_db[u1] < result.upper_threshold_db) ++u1;
    while (track.log_energy_db[u2] < result.upper_threshold_db) --u2;
    loud.push_back({placer.Tick(track.FrameTimeMs(u1)), placer.Tick(track.FrameTimeMs(u2))});
    fine_coarse.push_back({placer.Tick(track.FrameTimeMs(s.on) - 0.5 * track.window_ms),
                           placer.Tick(track.FrameTimeMs(s.off) + 0.5 * track.window_ms)});
  }
  const double zcr_threshold =
      SilenceZcrThreshold(features.fine, fine_coarse, options.zcr_threshold_per_s);
  const size_t last = features.fine.size() - 1;
  std::vector<Span> spans;
  for (size_t i = 0; i < fine_coarse.size(); ++i) {
    const size_t lo = spans.empty() ? 0 : spans.back().off + 1;
    const size_t hi = i + 1 < fine_coarse.size() ? fine_coarse[i + 1].on : last;
    const Span& c = loud[i];
    if (c.on > hi || lo > c.off) continue;
    Span s = placer.Grow(std::max(c.on, lo), std::min(c.off, hi), lo, hi);
    // An extension that would run to within a minimum pause of the syllable before is
    // following noise or that syllable's tail, not an initial: it is not taken.
    const size_t lo_extension =
        spans.empty() ? lo : std::min(s.on, spans.back().off + placer.Ticks(options.min_pause_ms) + 1);
    for (int pass = 0; pass < 2; ++pass) {
      const size_t on = pass == 0 ? placer.ExtendByFrication(s, lo_extension)
                                  : placer.ExtendByZcr(s.on, lo_extension, zcr_threshold);
      if (on > lo_extension || spans.empty()) s.on = on;
    }
    // A pause shorter than min_pause_ms after refinement (a tail that dipped below ITL
    // and rose again) does not separate syllables.
    if (!spans.empty() && placer.Time(s.on) - placer.Time(spans.back().off) < options.min_pause_ms) {
      spans.back().off = s.off;
    } else {
      spans.push_back(s);
    }
  }
  spans.erase(std::remove_if(spans.begin(), spans.end(),
                             [&](const Span& s) {
                               return placer.Time(s.off) - placer.Time(s.on) < options.min_syllable_ms;
                             }),
              spans.end());
  result.candidates = spans.size();
  return spans;
}

// Drops weak short blips, then merges the nearest neighbours, until `count` remain.
void MergeDown(const Placer& placer, std::vector<Span>& spans, size_t count, Segmentation& result) {
  while (spans.size() > count) {
    std::vector<double> peaks;
    for (const Span& s : spans) peaks.push_back(placer.fine().log_energy_db[placer.PeakTick(s.on, s.off)]);
    const double median = Percentile(peaks, 50.0);
    long weakest = -1;
    for (size_t i = 0; i < spans.size(); ++i) {
      const bool blip = peaks[i] < median - 20.0 &&
                        placer.Time(spans[i].off) - placer.Time(spans[i].on) < 100.0;
      if (blip && (weakest < 0 || peaks[i] < peaks[static_cast<size_t>(weakest)])) {
        weakest = static_cast<long>(i);
      }
    }
    if (weakest >= 0) {
      spans.erase(spans.begin() + weakest);
      continue;
    }
    size_t nearest = 0;
    for (size_t i = 1; i + 1 < spans.size(); ++i) {
      if (spans[i + 1].on - spans[i].off < spans[nearest + 1].on - spans[nearest].off) nearest = i;
    }
    spans[nearest].off = spans[nearest + 1].off;
    spans.erase(spans.begin() + static_cast<long>(nearest) + 1);
    ++result.merges;
  }
}

// Cuts the runs into `count` syllables (syllable_splitter.h); false when there is too
// little time for them, or far too few energy peaks: fewer than half the syllables
// would hold a peak of min_prominence_db, so the rest would be guesses.
bool SplitUp(const AudioClip& clip, const Placer& placer, const SegmenterOptions& options,
             std::vector<Span>& spans, size_t count, Segmentation& result) {
  const SplitContours contours = ComputeSplitContours(clip, placer.fine(), options.splitter);
  std::vector<TickSpan> runs;
  for (const Span& s : spans) runs.push_back({s.on, s.off});
  const std::vector<TickSpan> syllables = SplitSpans(contours, runs, count, options.splitter);
  if (syllables.size() != count) return false;
  size_t peaks = 0;
  for (const TickSpan& s : syllables) {
    peaks += PeakProminenceDb(contours, s) >= options.splitter.min_prominence_db;
  }
  if (2 * peaks < count) return false;
  result.splits = static_cast<int>(count - spans.size());
  spans.clear();
  for (const TickSpan& s : syllables) spans.push_back({s.on, s.off});
  return true;
}

// Nasal and lateral initials, voiced like the final: the nucleus rule cannot see where
// they end (r has frication enough).
bool IsSonorant(const std::string& initial) {
  return initial == "m" || initial == "n" || initial == "l";
}

// Cuts for the spans; spans split apart at a valley touch, and so do their syllables.
std::vector<SyllableCut> Cuts(const Placer& placer, const std::vector<Span>& spans) {
  std::vector<SyllableCut> cuts;
  for (size_t i = 0; i < spans.size(); ++i) {
    cuts.push_back(placer.Cut(spans[i]));
    if (i > 0 && spans[i].on == spans[i - 1].off + 1) cuts[i - 1].end_ms = cuts[i].start_ms;
  }
  return cuts;
}

}  // namespace

bool SegmenterOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* message) {
    if (why) *why = message;
    return false;
  };
  if (!features.IsValid(why)) return false;
  if (!(lower_threshold_db > 0.0 && upper_threshold_db >= lower_threshold_db)) {
    return fail("thresholds: need 0 < lower_threshold_db <= upper_threshold_db");
  }
  if (!(max_range_db > upper_threshold_db)) return fail("max_range_db must exceed upper_threshold_db");
  if (!(boundary_drop_db > 0.0)) return fail("boundary_drop_db must be positive");
  if (!(boundary_smoothing_ms >= 0.0 && boundary_bridge_ms >= 0.0)) {
    return fail("boundary smoothing and bridge must be zero or positive");
  }
  if (!(detection_margin >= 0.0)) return fail("detection_margin must be zero or positive");
  if (!(min_syllable_ms >= 0.0 && min_pause_ms >= 0.0)) return fail("durations must be zero or positive");
  if (!(zcr_lookback_ms >= 0.0 && zcr_min_run_ms > 0.0 && zcr_threshold_per_s > 0.0)) {
    return fail("zero-crossing extension: lookback >= 0, run and threshold > 0");
  }
  if (!(nucleus_drop_db > 0.0 && voiced_zcr_per_s > 0.0 && nucleus_min_ms > 0.0)) {
    return fail("nucleus: drop, zero-crossing rate and duration must be positive");
  }
  if (!(min_initial_ms >= 0.0)) return fail("min_initial_ms must be zero or positive");
  if (!splitter.IsValid(why)) return false;
  return true;
}

EnergySegmenter::EnergySegmenter(SegmenterOptions options) : options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("segmenter options: " + why);
}

Segmentation EnergySegmenter::Segment(const AudioClip& clip) const {
  Segmentation result;
  std::unique_ptr<Placer> placer;
  const std::vector<Span> spans = Detect(clip, options_, result, placer);
  if (placer) result.syllables = Cuts(*placer, spans);
  return result;
}

Segmentation EnergySegmenter::Segment(const AudioClip& clip,
                                      const std::vector<model::PinyinSyllable>& transcript) const {
  if (transcript.empty()) {
    throw std::invalid_argument("'" + clip.source_name + "': the transcript has no syllables");
  }
  Segmentation result;
  std::unique_ptr<Placer> placer;
  std::vector<Span> spans = Detect(clip, options_, result, placer);
  const size_t n = transcript.size();
  if (spans.empty() || !placer) {
    throw std::invalid_argument("'" + clip.source_name + "': the transcript has " + std::to_string(n) +
                                " syllables but no speech was found");
  }
  MergeDown(*placer, spans, n, result);
  if (spans.size() < n && !SplitUp(clip, *placer, options_, spans, n, result)) {
    throw std::invalid_argument(
        "'" + clip.source_name + "': the transcript has " + std::to_string(n) +
        " syllables but the recording has only " + std::to_string(spans.size()) +
        " runs of speech (" + std::to_string(result.candidates) +
        " syllables found) and too few energy peaks to cut them into that many");
  }
  result.syllables = Cuts(*placer, spans);
  for (size_t i = 0; i < n; ++i) {
    SyllableCut& cut = result.syllables[i];
    if (transcript[i].initial.empty()) {
      cut.final_start_ms = cut.start_ms;
    } else if (!cut.has_initial() || IsSonorant(transcript[i].initial)) {
      cut.final_start_ms = std::clamp(placer->VowelReachedMs(spans[i]),
                                      cut.start_ms + std::min(options_.min_initial_ms, 0.5 * (cut.end_ms - cut.start_ms)),
                                      0.5 * (cut.start_ms + cut.end_ms));
    }
  }
  return result;
}

}  // namespace dvm::audio
