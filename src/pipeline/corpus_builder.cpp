#include "pipeline/corpus_builder.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <cstdio>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "audio/segment_recording.h"
#include "io/atomic_file.h"
#include "io/curve_csv.h"
#include "io/json_text.h"
#include "io/labels.h"
#include "pipeline/content_hash.h"
#include "pipeline/error_text.h"

namespace dvm::pipeline {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

std::string CanonicalTranscript(const ManifestEntry& entry) {
  std::string out;
  for (const model::PinyinSyllable& s : entry.syllables) {
    if (!out.empty()) out += ' ';
    out += s.written;
  }
  return out;
}

std::string FormatOptionNumber(double v) { return io::FormatNumber(v); }

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

// The measurements of one entry as text, before they become a Recording.
struct Texts {
  std::string track_csv;
  std::string track_source;   // names the text in parse errors
  std::string labels;
  std::string labels_source;
  io::LabelFormat labels_format = io::LabelFormat::kTextGrid;
  std::vector<std::string> notes;  // Measurement::notes
};

fit::Recording RecordingFromTexts(const ManifestEntry& entry, const Texts& texts,
                                  const std::vector<std::string>& parameters) {
  const io::Track track = io::ParseTrack(texts.track_csv, texts.track_source);
  const model::Timeline timeline = texts.labels_format == io::LabelFormat::kTextGrid
                                       ? io::ParseTextGrid(texts.labels, texts.labels_source)
                                       : io::ParseAudacityLabels(texts.labels, texts.labels_source);
  if (entry.ready_pair && !entry.syllables.empty() && !timeline.syllables.empty() &&
      timeline.syllables.size() != entry.syllables.size()) {
    throw std::invalid_argument("'" + texts.labels_source + "' holds " +
                                std::to_string(timeline.syllables.size()) +
                                " syllables, the manifest line " +
                                std::to_string(entry.syllables.size()));
  }
  try {
    return fit::MakeRecording(entry.name, track, timeline, parameters);
  } catch (const std::invalid_argument&) {
    std::throw_with_nested(std::invalid_argument("'" + texts.track_source + "' with '" +
                                                 texts.labels_source + "'"));
  }
}

class Cache {
 public:
  explicit Cache(std::string dir) : dir_(std::move(dir)) {
    if (dir_.empty()) return;
    std::error_code ec;
    fs::create_directories(fs::path(dir_) / "recordings", ec);
    if (ec) throw std::runtime_error("cannot create the cache folder '" + dir_ + "': " + ec.message());
  }
  bool enabled() const { return !dir_.empty(); }

  // Temporaries of writes that a killed run never committed (io/atomic_file.h names them
  // TARGET.tmp-PID-…). Only old ones go: another process sharing the cache may be
  // writing a fresh one right now.
  void RemoveStaleTemporaries() const {
    if (dir_.empty()) return;
    std::error_code ec;
    const auto now = fs::file_time_type::clock::now();
    for (auto it = fs::recursive_directory_iterator(fs::path(dir_) / "recordings", ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (name.find(".tmp-") == std::string::npos || !it->is_regular_file(ec)) continue;
      const auto written = fs::last_write_time(it->path(), ec);
      if (!ec && now - written > std::chrono::hours(1)) fs::remove(it->path(), ec);
    }
  }

  std::string EntryDir(const std::string& key) const {
    return (fs::path(dir_) / "recordings" / key.substr(0, 2) / key).string();
  }
  bool HasEntry(const std::string& key) const { return fs::exists(fs::path(EntryDir(key)) / "entry.json"); }
  bool HasFailure(const std::string& key, std::string* reason) const {
    const fs::path p = fs::path(EntryDir(key)) / "failure.txt";
    if (!fs::exists(p)) return false;
    *reason = io::ReadFile(p.string());
    while (!reason->empty() && (reason->back() == '\n' || reason->back() == '\r')) reason->pop_back();
    return true;
  }
  Texts Load(const std::string& key) const {
    const fs::path d(EntryDir(key));
    Texts t;
    t.track_source = (d / "track.csv").string();
    t.labels_source = (d / "labels.TextGrid").string();
    t.track_csv = io::ReadFile(t.track_source);
    t.labels = io::ReadFile(t.labels_source);
    // Entries stored before notes were kept have none.
    const fs::path notes = d / "notes.txt";
    if (fs::exists(notes)) t.notes = SplitLines(io::ReadFile(notes.string()));
    return t;
  }
  void Store(const std::string& key, const ManifestEntry& entry, const Measurement& m) const {
    const fs::path d(EntryDir(key));
    fs::create_directories(d);
    std::error_code ec;
    fs::remove(d / "failure.txt", ec);
    io::WriteFileAtomically((d / "track.csv").string(), m.track_csv);
    io::WriteFileAtomically((d / "labels.TextGrid").string(), m.labels_textgrid);
    std::string notes;
    for (const std::string& note : m.notes) notes += note + "\n";
    io::WriteFileAtomically((d / "notes.txt").string(), notes);
    // Last: its presence says the entry is complete.
    io::WriteFileAtomically((d / "entry.json").string(),
                            "{\"media\": " + io::JsonString(entry.media) +
                                ", \"transcript\": " + io::JsonString(CanonicalTranscript(entry)) +
                                ", \"frames\": " + std::to_string(m.frames) +
                                ", \"lost_frames\": " + std::to_string(m.lost_frames) +
                                ", \"measure\": " + io::JsonString(kMeasureVersion) + "}\n");
  }
  void StoreFailure(const std::string& key, const std::string& reason) const {
    const fs::path d(EntryDir(key));
    fs::create_directories(d);
    io::WriteFileAtomically((d / "failure.txt").string(), reason + "\n");
  }

 private:
  std::string dir_;
};

Texts TextsOf(const Measurement& m, const std::string& name) {
  Texts t;
  t.track_csv = m.track_csv;
  t.track_source = name + " (track)";
  t.labels = m.labels_textgrid;
  t.labels_source = name + " (labels)";
  t.notes = m.notes;
  return t;
}

void ProcessEntry(const ManifestEntry& entry, const BuildOptions& options, const Cache& cache,
                  bool in_shard, EntryOutcome* out, std::optional<fit::Recording>* recording) {
  out->line = entry.line;
  out->media = entry.media;
  out->name = entry.name;
  if (!in_shard) {
    out->status = EntryStatus::kSkipped;
    out->reason = "another shard's";
    return;
  }
  Texts texts;
  if (entry.ready_pair) {
    texts.track_source = entry.track_path;
    texts.labels_source = entry.labels_path;
    texts.track_csv = io::ReadFile(entry.track_path);
    texts.labels = io::ReadFile(entry.labels_path);
    texts.labels_format = io::LabelFormatForPath(entry.labels_path);
    out->content_key = Sha256Hex("pair\n" + Sha256Hex(texts.track_csv) + "\n" +
                                 Sha256Hex(texts.labels) + "\n" + CanonicalTranscript(entry));
  } else {
    const std::string video_sha = Sha256OfFile(entry.video_path);
    out->content_key = CacheKey(entry, video_sha, options.measure);
    std::string failure;
    bool loaded = false;
    if (cache.enabled() && cache.HasEntry(out->content_key)) {
      try {
        texts = cache.Load(out->content_key);
        out->cached = true;
        loaded = true;
      } catch (const std::exception&) {
        loaded = false;  // unreadable: measure again
      }
    }
    if (!loaded && cache.enabled() && !options.retry_failed &&
        cache.HasFailure(out->content_key, &failure)) {
      out->cached = true;
      throw std::runtime_error(failure);
    }
    if (!loaded) {
      Measurement m;
      try {
        m = MeasureVideo(entry, options.measure);
      } catch (const std::invalid_argument& e) {
        // The content is at fault (no face, audio without the transcript's syllables):
        // remember it. I/O and environment failures (std::runtime_error) are retried.
        if (cache.enabled()) cache.StoreFailure(out->content_key, ErrorText(e));
        throw;
      }
      out->measured = true;
      if (cache.enabled()) {
        cache.Store(out->content_key, entry, m);
        texts = cache.Load(out->content_key);
      } else {
        texts = TextsOf(m, entry.media);
      }
    }
  }
  *recording = RecordingFromTexts(entry, texts, options.parameters);
  long frames = 0, lost = 0;
  for (bool v : (*recording)->valid) {
    ++frames;
    lost += v ? 0 : 1;
  }
  out->frames = frames;
  out->lost_frames = lost;
  out->notes = texts.notes;
  out->status = EntryStatus::kUsed;
}

}  // namespace

std::string MeasureOptions::Fingerprint() const {
  const audio::SegmenterOptions& s = segmenter;
  std::string f = std::string(kMeasureVersion) + " dvm " + DVM_VERSION + " segmenter";
  for (double v : {s.upper_threshold_db, s.lower_threshold_db, s.max_range_db, s.boundary_drop_db,
                   s.detection_margin, s.boundary_smoothing_ms, s.boundary_bridge_ms,
                   s.min_syllable_ms, s.min_pause_ms, s.zcr_lookback_ms, s.zcr_threshold_per_s,
                   s.zcr_min_run_ms, s.nucleus_drop_db, s.voiced_zcr_per_s, s.nucleus_min_ms,
                   s.min_initial_ms, s.sonorant_drop_db, s.splitter.min_valley_db}) {
    f += " " + FormatOptionNumber(v);
  }
  if (use_roi) {
    f += " roi " + std::to_string(roi.x) + "," + std::to_string(roi.y) + "," +
         std::to_string(roi.width) + "," + std::to_string(roi.height);
  }
  f += " deinterlace " + std::to_string(static_cast<int>(deinterlace));
  // Only when not the default, so that the entries measured before --starts keep their key.
  if (starts != 1) f += " starts " + std::to_string(starts);
  return f;
}

Measurement MeasureVideo(const ManifestEntry& entry, const MeasureOptions& options) {
  if (entry.ready_pair) throw std::invalid_argument("MeasureVideo: '" + entry.media + "' is a ready pair");
  const std::string& path = entry.video_path;
  audio::SegmentOptions segment;
  segment.segmenter = options.segmenter;
  segment.transcript = CanonicalTranscript(entry);
  const audio::RecordingSegmentation segmentation = audio::SegmentRecording(path, segment);

  tracking::TrackVideoOptions track;
  track.input = path;
  track.use_roi = options.use_roi;
  track.roi = options.roi;
  track.source.deinterlace = options.deinterlace;
  track.starts = options.starts;
  track.keep_frames = true;
  const tracking::TrackVideoResult tracked = tracking::TrackVideo(track);
  if (tracked.frames == 0) throw std::invalid_argument("'" + path + "': the video has no frames");
  if (tracked.lost_frames >= tracked.frames) {
    const std::string hint = options.use_roi ? "" : " (for close-ups of the mouth, give its region: --roi)";
    throw std::invalid_argument("'" + path + "': no face or mouth found: the tracker lost all " +
                                std::to_string(tracked.frames) + " frames" + hint);
  }
  Measurement m;
  m.track_csv = io::FormatTrack(tracked.track);
  m.labels_textgrid = io::FormatTextGrid(segmentation.timeline);
  m.frames = tracked.frames;
  m.lost_frames = tracked.lost_frames;
  m.notes = tracking::TrackNotes(path, tracked);
  if (tracked.lost_frames > 0) {
    m.notes.push_back("'" + path + "': the mouth was lost on " + std::to_string(tracked.lost_frames) + " of " +
                      std::to_string(tracked.frames) + " frames; the model learns from the others");
  }
  return m;
}

std::string CacheKey(const ManifestEntry& entry, const std::string& video_sha256,
                     const MeasureOptions& options) {
  return Sha256Hex(options.Fingerprint() + "\nvideo " + video_sha256 + "\ntranscript " +
                   CanonicalTranscript(entry) + "\n");
}

bool BuildOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (jobs < 1) return fail("jobs must be at least 1");
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count) {
    return fail("shard must be K/N with 1 <= K <= N");
  }
  if (parameters.empty()) return fail("no mouth parameters to keep");
  if (measure.starts < 1 || measure.starts > tracking::kMaxStarts) {
    return fail("starts must be in 1.." + std::to_string(tracking::kMaxStarts));
  }
  std::string segmenter_why;
  if (!measure.segmenter.IsValid(&segmenter_why)) return fail("segmenter: " + segmenter_why);
  return true;
}

BuildResult BuildCorpus(const Manifest& manifest, const BuildOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("BuildCorpus: " + why);
  const Cache cache(options.cache_dir);
  cache.RemoveStaleTemporaries();
  const size_t n = manifest.entries.size();
  BuildResult result;
  result.outcomes.resize(n);
  std::vector<std::optional<fit::Recording>> recordings(n);
  std::vector<bool> in_shard(n, true);
  long video_ordinal = 0;
  for (size_t i = 0; i < n; ++i) {
    if (options.shard_count > 1) {
      in_shard[i] = !manifest.entries[i].ready_pair &&
                    video_ordinal % options.shard_count == options.shard_index;
    }
    if (!manifest.entries[i].ready_pair) ++video_ordinal;
  }

  std::atomic<size_t> next{0};
  std::mutex report_mutex;
  size_t done = 0;
  auto work = [&] {
    for (size_t i = next++; i < n; i = next++) {
      const auto started = Clock::now();
      EntryOutcome& out = result.outcomes[i];
      try {
        ProcessEntry(manifest.entries[i], options, cache, in_shard[i], &out, &recordings[i]);
      } catch (const std::exception& e) {
        out.status = EntryStatus::kFailed;
        out.reason = ErrorText(e);
        recordings[i].reset();
      }
      out.seconds = std::chrono::duration<double>(Clock::now() - started).count();
      std::lock_guard<std::mutex> lock(report_mutex);
      ++done;
      if (options.progress) options.progress(done, n, out);
    }
  };
  const int threads = static_cast<int>(std::min<size_t>(static_cast<size_t>(options.jobs), std::max<size_t>(n, 1)));
  if (threads <= 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(work);
    for (std::thread& t : pool) t.join();
  }

  result.corpus.parameters = options.parameters;
  Sha256 corpus_hash;
  for (size_t i = 0; i < n; ++i) {
    const EntryOutcome& out = result.outcomes[i];
    result.measured += out.measured ? 1 : 0;
    result.cached += out.cached ? 1 : 0;
    switch (out.status) {
      case EntryStatus::kUsed:
        ++result.used;
        result.corpus.recordings.push_back(std::move(*recordings[i]));
        result.corpus_outcomes.push_back(i);
        corpus_hash.Update(out.content_key + "\n");
        break;
      case EntryStatus::kFailed:
        ++result.failed;
        result.bad_lines.push_back({out.line, out.media, out.reason});
        break;
      case EntryStatus::kSkipped:
        ++result.skipped;
        break;
    }
  }
  result.corpus_sha256 = corpus_hash.HexDigest();
  result.bad_lines.insert(result.bad_lines.end(), manifest.problems.begin(), manifest.problems.end());
  std::stable_sort(result.bad_lines.begin(), result.bad_lines.end(),
                   [](const LineProblem& a, const LineProblem& b) { return a.line < b.line; });
  return result;
}

void ParseShard(const std::string& text, int* shard_index, int* shard_count) {
  int k = 0, count = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &k, &count, &tail) != 2 || count < 1 || k < 1 || k > count) {
    throw std::invalid_argument("--shard wants K/N with 1 <= K <= N, got '" + text + "'");
  }
  *shard_index = k - 1;
  *shard_count = count;
}

std::string CorpusJson(const Manifest& manifest, const BuildResult& result) {
  long frames = 0;
  for (const fit::Recording& r : result.corpus.recordings) {
    for (bool v : r.valid) frames += v ? 1 : 0;
  }
  return "{\"manifest\": " + io::JsonString(fs::path(manifest.path).filename().string()) +
         ", \"recordings\": " + std::to_string(result.used) +
         ", \"frames\": " + std::to_string(frames) +
         ", \"bad_lines\": " + std::to_string(result.bad_lines.size()) +
         ", \"sha256\": " + io::JsonString(result.corpus_sha256) + "}";
}

}  // namespace dvm::pipeline
