#pragma once
// From a manifest to the fitter's corpus: per line, the measurements (a tracked video and
// its segmented audio, or a ready TRACK.csv|LABELS pair), normalised to MW0 and turned
// into a fit::Recording. This is `dvm train`, `dvm eval` and `dvm batch` up to the fit.
//
//   dvm::pipeline::Manifest manifest = dvm::pipeline::ReadManifest("corpus/manifest.tsv");
//   dvm::pipeline::BuildOptions options;
//   options.cache_dir = "cache";     // optional: content-addressed, see below
//   options.jobs = 2;
//   dvm::pipeline::BuildResult r = dvm::pipeline::BuildCorpus(manifest, options);
//   // r.corpus: the good recordings in manifest order; r.outcomes: every entry's fate.
//
// Video lines: the audio is segmented with the line's transcript (audio/segment_recording.h)
// and the video tracked (tracking/track_video.h); both carry the container's stream clock
// (media/video_reader.h), so the phone times and frame times compare directly. The track
// (px) and the labels are then what the fitter reads, normalised to MW0
// (fit::MakeRecording, model/normalisation.h).
//
// A line that fails (missing or unreadable file, a video with no face, a corrupt file,
// a transcript the audio does not match, no silent frame for MW0 …) becomes an outcome
// with its reason; the other lines go on. BuildCorpus itself throws only for bad options
// or an unusable cache folder.
//
// Cache. With cache_dir, each video's measurements are stored under the SHA-256 of the
// video's bytes, the transcript and the measuring version (CacheKey):
//   DIR/recordings/ab/abcdef…/track.csv, labels.TextGrid, notes.txt, entry.json   (success)
//   DIR/recordings/ab/abcdef…/failure.txt      (a video whose content failed: no face …)
// every file written atomically and entry.json last, so a run killed at any moment
// leaves only complete entries and a rerun measures only what is missing, new or changed.
// Cached failures are reported again without re-measuring unless retry_failed.
// Temporaries left by a killed write (older than an hour) are removed at the start.
// Recordings are always built from the measurement *text* (fresh or cached alike), so a
// corpus is the same bit for bit whether it was measured now, earlier, by another shard,
// or with any number of jobs.
//
// Shards: with shard_count N > 1, only the video lines whose ordinal among the video
// lines is ≡ shard_index (mod N) are measured into the cache; nothing else is done with
// the others (outcome kSkipped). A later run without shards finds them all cached.

#include <functional>
#include <string>
#include <vector>

#include "audio/energy_segmenter.h"
#include "fit/recording.h"
#include "pipeline/manifest.h"
#include "tracking/track_video.h"

namespace dvm::pipeline {

// Bump when the measuring changes in a way that makes old cache entries wrong: whenever
// what `dvm track` writes for a recording changes (the fits, the frames the reader gives
// and their times) or the segmentation does. 3: interlaced video deinterlaced, exact
// timestamps, and the tracker's changes since 2. 4: interior darker than the skin.
// 5: starts shaped as no mouth passed over, thin gaps read off the seam. 6: fits scored
// wherever their contours lie in the frame, frames without a mouth lost while the track
// goes on, lips drawn around a gap taken for them. 7: starts without a lower lip passed
// over, and starts shaped as no mouth passed over for a few searches. 8: the lower lip's
// edge from chroma where the shadow under it passed for lip.
inline constexpr const char* kMeasureVersion = "dvm-measure/8";

struct MeasureOptions {
  audio::SegmenterOptions segmenter;
  bool use_roi = false;  // search the mouth in roi instead of below a detected face
  tracking::MouthRegionPx roi;
  // Interlaced video: deinterlaced per frame (default) or per field (twice the frame rate,
  // twice the time resolution of the curves the model learns from), or read as stored.
  media::Deinterlace deinterlace = media::Deinterlace::kFrames;
  int starts = 1;  // tracks side by side, their mean reported (TrackVideoOptions::starts)
  // What the cache key must include besides the content: version and options.
  std::string Fingerprint() const;
};

// One video measured: track (px) and labels, as the text of their file formats.
struct Measurement {
  std::string track_csv;        // io::FormatTrack
  std::string labels_textgrid;  // io::FormatTextGrid
  long frames = 0;
  long lost_frames = 0;
  // What a person should check, one line each naming the video: tracking::TrackNotes and
  // frames lost. Kept in the cache with the measurements, reported again when reused.
  std::vector<std::string> notes;
};

// Segments the audio with the entry's transcript and tracks the video. Throws (naming the
// file) when the video cannot be read, has no audio, the audio does not hold the
// transcript's syllables, or the tracker finds no mouth in any frame.
Measurement MeasureVideo(const ManifestEntry& entry, const MeasureOptions& options);

std::string CacheKey(const ManifestEntry& entry, const std::string& video_sha256,
                     const MeasureOptions& options);

struct BuildOptions {
  MeasureOptions measure;
  std::vector<std::string> parameters = {"width", "opening", "upper", "lower"};
  std::string cache_dir;   // empty: no cache
  int jobs = 1;            // recordings measured at once
  int shard_index = 0;     // 0-based, < shard_count
  int shard_count = 1;
  bool retry_failed = false;
  // Called (from the measuring threads, one at a time) as each entry is done.
  std::function<void(size_t done, size_t total, const struct EntryOutcome&)> progress;

  bool IsValid(std::string* why) const;
};

enum class EntryStatus { kUsed, kFailed, kSkipped };

struct EntryOutcome {
  int line = 0;
  std::string media;
  std::string name;
  EntryStatus status = EntryStatus::kFailed;
  std::string reason;        // kFailed: why
  bool cached = false;       // measurements (or the failure) came from the cache
  bool measured = false;     // measured in this run
  std::string content_key;   // CacheKey, or the hash of a ready pair's files
  long frames = 0;
  long lost_frames = 0;
  std::vector<std::string> notes;  // kUsed video lines: Measurement::notes (fresh or cached)
  double seconds = 0.0;      // wall time spent on this entry
};

struct BuildResult {
  fit::Corpus corpus;                   // kUsed entries, manifest order
  std::vector<size_t> corpus_outcomes;  // per corpus recording, its index in outcomes
  std::vector<EntryOutcome> outcomes;   // per manifest entry, in order
  std::vector<LineProblem> bad_lines;   // manifest problems and failed entries, by line
  int used = 0, failed = 0, skipped = 0, measured = 0, cached = 0;
  std::string corpus_sha256;            // over the used entries' content keys, in order
};

BuildResult BuildCorpus(const Manifest& manifest, const BuildOptions& options);

// `"K/N"` (1 ≤ K ≤ N) → shard_index K−1, shard_count N; throws std::invalid_argument.
void ParseShard(const std::string& text, int* shard_index, int* shard_count);

// A JSON object describing the corpus for the model's `training.corpus`.
std::string CorpusJson(const Manifest& manifest, const BuildResult& result);

}  // namespace dvm::pipeline
