#include "render/corpus_renderer.h"

#include <cctype>
#include <exception>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/labels.h"

namespace dvm::render {
namespace {

const char* const kGroups[] = {"final", "cv", "other"};

std::string GroupOf(const std::vector<model::PinyinSyllable>& syllables) {
  bool all_finals = true, all_cv = true;
  for (const model::PinyinSyllable& s : syllables) {
    all_finals = all_finals && s.initial.empty() && s.final_visemes.size() == 1;
    all_cv = all_cv && !s.initial.empty();
  }
  return all_finals ? "final" : all_cv ? "cv" : "other";
}

std::string GroupTitle(const std::string& group) {
  if (group == "final") return "single-shape finals alone (silence, final, silence)";
  if (group == "cv") return "initial + final syllables (silence, initial, final, silence)";
  return "other syllables";
}

std::string JoinWritten(const std::vector<model::PinyinSyllable>& syllables, const char* separator) {
  std::string out;
  for (const model::PinyinSyllable& s : syllables) {
    if (!out.empty()) out += separator;
    out += s.written;
  }
  return out;
}

// A file stem from pinyin: ü (any spelling) as v, anything but letters and digits as '-'.
std::string StemOf(const std::vector<model::PinyinSyllable>& syllables) {
  std::string stem;
  for (const model::PinyinSyllable& s : syllables) {
    if (!stem.empty()) stem += '_';
    const std::string& w = s.written;
    for (size_t i = 0; i < w.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(w[i]);
      if (std::isalnum(c)) {
        stem += static_cast<char>(std::tolower(c));
      } else if (c == 0xC3 && i + 1 < w.size() && (w[i + 1] == '\xBC' || w[i + 1] == '\x9C')) {
        stem += 'v';
        ++i;
      } else if (c == ':') {
        if (!stem.empty() && stem.back() == 'u') stem.back() = 'v';
      } else {
        stem += '-';
      }
    }
  }
  return stem;
}

}  // namespace

std::vector<CorpusRecording> ParseSyllableList(const std::string& text, const std::string& source_name) {
  std::map<std::string, std::vector<CorpusRecording>> by_group;
  std::map<std::string, int> uses;
  std::istringstream in(text);
  std::string line;
  for (size_t number = 1; std::getline(in, line); ++number) {
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    CorpusRecording recording;
    try {
      recording.syllables = model::ParsePinyinList(line);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(source_name + ":" + std::to_string(number) + ": " + e.what());
    }
    if (recording.syllables.empty()) continue;
    recording.group = GroupOf(recording.syllables);
    const std::string base = recording.group + "_" + StemOf(recording.syllables);
    const int use = ++uses[base];
    recording.name = use == 1 ? base : base + "_" + std::to_string(use);
    by_group[recording.group].push_back(std::move(recording));
  }
  std::vector<CorpusRecording> recordings;
  for (const char* group : kGroups) {
    for (CorpusRecording& r : by_group[group]) recordings.push_back(std::move(r));
  }
  if (recordings.empty()) throw std::invalid_argument(source_name + ": no syllables in the list");
  return recordings;
}

std::vector<CorpusRecording> ReadSyllableList(const std::string& path) {
  return ParseSyllableList(io::ReadFile(path), path);
}

std::string FormatManifest(const std::vector<CorpusRecording>& recordings) {
  std::string out = "# dvm corpus manifest: media<TAB>pinyin, paths relative to this file\n";
  std::string group;
  for (const CorpusRecording& r : recordings) {
    if (r.group != group) {
      group = r.group;
      out += "# group " + group + ": " + GroupTitle(group) + "\n";
    }
    out += r.name + ".mp4\t" + JoinWritten(r.syllables, " ") + "\n";
  }
  return out;
}

bool CorpusOptions::IsValid(std::string* why) const {
  return render.IsValid(why) && speech.IsValid(why);
}

CorpusReport RenderCorpus(const std::vector<CorpusRecording>& recordings,
                          const model::VisemeModel& model, const CorpusOptions& options,
                          const std::string& out_dir, const CorpusProgress& progress) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("corpus options: " + why);
  if (!model.IsValid(&why)) throw std::invalid_argument("reference model: " + why);
  if (recordings.empty()) throw std::invalid_argument("corpus: no recordings to render");
  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  if (error) throw std::runtime_error("cannot create '" + out_dir + "': " + error.message());

  const media::FrameRate rate = media::FrameRateFromFps(options.render.fps);
  CorpusReport report;
  for (size_t k = 0; k < recordings.size(); ++k) {
    const CorpusRecording& recording = recordings[k];
    const std::string stem = (std::filesystem::path(out_dir) / recording.name).string();
    try {
      const speech::SpokenUtterance spoken = speech::SpeakSyllables(recording.syllables, options.speech);
      const std::vector<double> times = FrameTimesMs(spoken.duration_ms(), rate);
      const model::Curves curves = FrameCurvesFromModel(model, spoken.timeline, times);
      RenderOptions render = options.render;
      render.scene.seed = options.render.scene.seed + k;
      const media::AudioTrack audio{spoken.samples, spoken.sample_rate_hz};
      RenderProgress frame_progress;
      if (progress) {
        frame_progress = [&](long done, long total) { progress(k, recordings.size(), done, total); };
      }
      const RenderReport r = RenderVideo(curves, &audio, render, stem + ".mp4", stem + ".truth.csv",
                                         frame_progress);
      io::WriteLabels(stem + ".TextGrid", spoken.timeline);
      report.recordings.push_back({recording.name, recording.group, r.frames, r.duration_ms, r.clamped_frames});
      report.frames += r.frames;
      report.clamped_frames += r.clamped_frames;
    } catch (...) {
      std::throw_with_nested(std::runtime_error("corpus recording '" + recording.name + "' (" +
                                                JoinWritten(recording.syllables, " ") + ")"));
    }
  }
  io::WriteFileAtomically((std::filesystem::path(out_dir) / "manifest.tsv").string(),
                          FormatManifest(recordings));
  return report;
}

}  // namespace dvm::render
