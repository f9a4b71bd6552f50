#include "pipeline/manifest.h"

#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/labels.h"
#include "pipeline/error_text.h"

namespace dvm::pipeline {
namespace {

std::string Trim(const std::string& s) {
  const char* kSpace = " \t\r\n";
  const size_t a = s.find_first_not_of(kSpace);
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(kSpace);
  return s.substr(a, b - a + 1);
}

std::string Resolve(const std::string& directory, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || directory.empty()) return p.lexically_normal().string();
  return (std::filesystem::path(directory) / p).lexically_normal().string();
}

std::string StemOf(const std::string& path) {
  std::string stem = std::filesystem::path(path).stem().string();
  for (const char* suffix : {".track", ".truth"}) {
    const std::string s(suffix);
    if (stem.size() > s.size() && stem.compare(stem.size() - s.size(), s.size(), s) == 0) {
      stem.resize(stem.size() - s.size());
    }
  }
  return stem;
}

}  // namespace

Manifest ParseManifest(const std::string& text, const std::string& directory,
                       const std::string& source_name) {
  Manifest manifest;
  manifest.path = source_name;
  std::map<std::string, int> name_uses;
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    const size_t hash = raw.find('#');
    const std::string content = hash == std::string::npos ? raw : raw.substr(0, hash);
    if (Trim(content).empty()) continue;
    auto problem = [&](const std::string& media, const std::string& reason) {
      manifest.problems.push_back({line, media, reason});
    };
    const size_t tab = content.find('\t');
    if (tab == std::string::npos) {
      problem(Trim(content), "expected MEDIA<TAB>pinyin…, found no tab");
      continue;
    }
    ManifestEntry entry;
    entry.line = line;
    entry.media = Trim(content.substr(0, tab));
    entry.transcript = Trim(content.substr(tab + 1));
    if (entry.media.empty()) {
      problem("", "the media field is empty");
      continue;
    }
    const size_t bar = entry.media.find('|');
    if (bar != std::string::npos) {
      const std::string track = Trim(entry.media.substr(0, bar));
      const std::string labels = Trim(entry.media.substr(bar + 1));
      if (track.empty() || labels.empty() || labels.find('|') != std::string::npos) {
        problem(entry.media, "a ready pair is written TRACK.csv|LABELS");
        continue;
      }
      try {
        io::LabelFormatForPath(labels);
      } catch (const std::exception& e) {
        problem(entry.media, ErrorText(e));
        continue;
      }
      entry.ready_pair = true;
      entry.track_path = Resolve(directory, track);
      entry.labels_path = Resolve(directory, labels);
      entry.name = StemOf(track);
    } else {
      if (entry.transcript.empty()) {
        problem(entry.media, "no transcript: a video line needs the pinyin spoken");
        continue;
      }
      entry.video_path = Resolve(directory, entry.media);
      entry.name = StemOf(entry.media);
    }
    try {
      entry.syllables = model::ParsePinyinList(entry.transcript);
    } catch (const std::exception& e) {
      problem(entry.media, "illegal pinyin: " + ErrorText(e));
      continue;
    }
    const int uses = ++name_uses[entry.name];
    if (uses > 1) entry.name += "#" + std::to_string(uses);
    manifest.entries.push_back(std::move(entry));
  }
  return manifest;
}

Manifest ReadManifest(const std::string& path) {
  const std::string text = io::ReadFile(path);
  Manifest manifest =
      ParseManifest(text, std::filesystem::path(path).parent_path().string(), path);
  return manifest;
}

std::string DescribeProblem(const std::string& manifest_path, const LineProblem& problem) {
  std::string out = manifest_path + ":" + std::to_string(problem.line) + ": ";
  if (!problem.media.empty()) out += problem.media + ": ";
  return out + problem.reason;
}

}  // namespace dvm::pipeline
