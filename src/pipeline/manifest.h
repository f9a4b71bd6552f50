#pragma once
// The corpus manifest (SPEC §3): a TSV with one recording per line,
//   MEDIA<TAB>pinyin pinyin …
// paths relative to the manifest, `#` starting a comment, blank lines skipped. MEDIA is a
// video with its audio, or a ready pair TRACK.csv|LABELS (a track CSV in px and phone
// labels as TextGrid or Audacity labels), for which nothing is tracked or segmented.
//
//   dvm::pipeline::Manifest m = dvm::pipeline::ReadManifest("corpus/manifest.tsv");
//   for (const auto& e : m.entries) …          // the well-formed lines, in order
//   for (const auto& p : m.problems) …         // the malformed ones: line and reason
//
// A malformed line (no tab, an empty media field, an illegal pinyin syllable, a video
// line without a transcript, a label file of unknown type) does not stop the reading:
// it becomes a LineProblem and the other lines go on.

#include <string>
#include <vector>

#include "model/pinyin.h"

namespace dvm::pipeline {

struct ManifestEntry {
  int line = 0;               // 1-based line in the manifest
  std::string media;          // the media field as written
  std::string name;           // recording name: the file stem (track stem for a pair)
  bool ready_pair = false;    // TRACK.csv|LABELS
  std::string video_path;     // resolved against the manifest's folder (video lines)
  std::string track_path;     // resolved (ready pairs)
  std::string labels_path;    // resolved (ready pairs)
  std::string transcript;     // the pinyin as written, space-separated
  std::vector<model::PinyinSyllable> syllables;  // parsed; may be empty for a ready pair
};

struct LineProblem {
  int line = 0;
  std::string media;   // as written, may be empty
  std::string reason;
};

struct Manifest {
  std::string path;
  std::vector<ManifestEntry> entries;
  std::vector<LineProblem> problems;
};

// Throws std::runtime_error naming the file when it cannot be read. Never throws for a
// malformed line (see above).
Manifest ReadManifest(const std::string& path);
// `directory` resolves relative paths; source_name names the text in problems.
Manifest ParseManifest(const std::string& text, const std::string& directory,
                       const std::string& source_name);

// "manifest.tsv:12: reason" for messages.
std::string DescribeProblem(const std::string& manifest_path, const LineProblem& problem);

}  // namespace dvm::pipeline
