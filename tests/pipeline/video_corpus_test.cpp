// The video path of the pipeline on a small rendered corpus (espeak-ng speech, a face
// photo, known truth): measuring, bad lines, the cache (resume, reruns, shards, jobs).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "../io/temp_dir.h"
#include "audio/audio_source.h"
#include "fit/staged_fitter.h"
#include "io/atomic_file.h"
#include "io/curve_csv.h"
#include "io/model_json.h"
#include "media/video_writer.h"
#include "pair_corpus.h"
#include "pipeline/corpus_builder.h"
#include "render/corpus_renderer.h"
#include "render/face_scene.h"
#include "tracking/track_video.h"

namespace dvm::pipeline {
namespace {

namespace fs = std::filesystem;

void WriteNoFaceVideo(const std::string& d) {
  // Grey frames over the speech of a good recording.
  const audio::AudioClip clip = audio::ReadAudio(d + "/final_a1.mp4");
  media::AudioTrack audio{clip.samples, static_cast<int>(clip.sample_rate_hz)};
  media::VideoWriterOptions options;
  options.width = 160;
  options.height = 120;
  io::AtomicFile file(d + "/noface.mp4");
  media::VideoWriter writer(file.stream(), options, &audio, "noface.mp4");
  media::VideoFrame frame;
  frame.width = 160;
  frame.height = 120;
  frame.pixels.assign(160 * 120 * 3, 128);
  for (int i = 0; i < 20; ++i) writer.Write(frame);
  writer.Finish();
  file.Commit();
}

class VideoCorpus : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!fs::exists(render::kSampleFacePhoto)) return;
    media::SilenceLibavLog();
    dir_ = new dvm::testing::TempDir;
    render::CorpusOptions options;
    options.render.scene.width_px = 320;
    options.render.scene.height_px = 240;
    options.render.scene.mouth_width_px = 60.0;
    options.render.scene.face_path = render::kSampleFacePhoto;
    options.render.scene.noise_sigma = 1.0;
    const auto list = render::ParseSyllableList("a1\nba1\no1\n", "list.txt");
    render::RenderCorpus(list, testing::SampleReferenceModel(), options, Corpus());
    WriteNoFaceVideo(Corpus());
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    if (!dir_) GTEST_SKIP() << "no face photo " << render::kSampleFacePhoto << " (package facedetect)";
  }
  static std::string Corpus() { return dir_->File("corpus"); }
  // The corpus' final_a1.mp4 through ffmpeg with `video_options` (filters, codec) into
  // Corpus()/name, its sound copied.
  static void Derive(const std::string& video_options, const std::string& name) {
    const std::string command = "ffmpeg -nostdin -v error -y -i '" + Corpus() + "/final_a1.mp4' " + video_options +
                                " -c:a copy '" + Corpus() + "/" + name + "'";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
  }
  static std::string ManifestPath() { return Corpus() + "/manifest.tsv"; }

  static dvm::testing::TempDir* dir_;
};
dvm::testing::TempDir* VideoCorpus::dir_ = nullptr;

std::string CorpusText(const fit::Corpus& corpus) {
  // Every number of every recording, exactly.
  std::string out;
  for (const fit::Recording& r : corpus.recordings) {
    out += r.name + " " + io::FormatNumber(r.mw0_px) + "\n";
    for (const auto& p : r.timeline.phones) out += p.viseme + io::FormatNumber(p.start_ms) + ",";
    for (size_t i = 0; i < r.times_ms.size(); ++i) {
      out += io::FormatNumber(r.times_ms[i]) + (r.valid[i] ? "" : "x");
      for (const auto& v : r.values_mw) out += "," + io::FormatNumber(v[i]);
      out += "\n";
    }
  }
  return out;
}

size_t FilesNamed(const std::string& dir, const std::string& name) {
  size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) n += e.path().filename() == name ? 1 : 0;
  return n;
}

TEST_F(VideoCorpus, MeasuresVideosOnTheStreamClockInMW0) {
  const BuildResult r = BuildCorpus(ReadManifest(ManifestPath()), {});
  ASSERT_EQ(r.used, 3) << (r.bad_lines.empty() ? "" : r.bad_lines[0].reason);
  EXPECT_EQ(r.measured, 3);
  for (const fit::Recording& rec : r.corpus.recordings) {
    EXPECT_NEAR(rec.mw0_px, 60.0, 3.0) << rec.name;
    // The segmenter's speech lies inside the recording, after its lead silence.
    const auto speech = model::SpeechPhones(rec.timeline);
    ASSERT_FALSE(speech.empty());
    EXPECT_GT(speech.front().start_ms, 100.0);
    EXPECT_LT(speech.back().end_ms, rec.times_ms.back());
    EXPECT_GT(rec.ValidCount(), static_cast<long>(3 * rec.times_ms.size()));
  }
}

TEST_F(VideoCorpus, BadLinesAreReportedAndTheGoodOnesUsed) {
  const std::string d = Corpus();
  {
    std::ofstream corrupt(d + "/corrupt.mp4", std::ios::binary);
    const std::string head = io::ReadFile(d + "/final_a1.mp4").substr(0, 2000);
    corrupt << head;  // a truncated MP4
  }
  const std::string text = io::ReadFile(ManifestPath()) +
                           "missing.mp4\ta1\n"
                           "noface.mp4\ta1\n"
                           "corrupt.mp4\ta1\n"
                           "final_a1.mp4\ta1 qq1\n";
  io::WriteFileAtomically(d + "/bad.tsv", text);
  const pipeline::Manifest manifest = ReadManifest(d + "/bad.tsv");
  const int first_bad = manifest.entries.back().line - 2;  // missing.mp4
  const BuildResult r = BuildCorpus(manifest, {});
  EXPECT_EQ(r.used, 3);
  ASSERT_EQ(r.bad_lines.size(), 4u);
  const char* expect[] = {"missing.mp4", "noface.mp4", "corrupt.mp4", "qq1"};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(r.bad_lines[k].line, first_bad + k);
    EXPECT_NE(r.bad_lines[k].reason.find(expect[k]), std::string::npos) << r.bad_lines[k].reason;
  }
  EXPECT_NE(r.bad_lines[1].reason.find("no face"), std::string::npos) << r.bad_lines[1].reason;
}

// An interlaced recording (a rendered one woven by ffmpeg into half as many interlaced
// frames, its sound kept) is deinterlaced one frame per frame by default, and one per
// field when asked: twice the curve samples, half the time between them, on the same
// clock; the two are cached apart.
TEST_F(VideoCorpus, InterlacedVideosAreMeasuredPerFieldWhenAsked) {
  if (std::system("ffmpeg -version > /dev/null 2>&1") != 0) GTEST_SKIP() << "ffmpeg not installed";
  const std::string d = Corpus();
  Derive("-vf tinterlace=mode=interleave_top -flags +ildct+ilme -c:v libx264 -crf 18 -x264-params tff=1",
         "woven_a1.mp4");
  io::WriteFileAtomically(d + "/woven.tsv", "woven_a1.mp4\ta1\n");
  const pipeline::Manifest manifest = ReadManifest(d + "/woven.tsv");
  dvm::testing::TempDir cache;
  BuildOptions frames;
  frames.cache_dir = cache.path().string();
  BuildOptions fields = frames;
  fields.measure.deinterlace = media::Deinterlace::kFields;
  EXPECT_NE(frames.measure.Fingerprint(), fields.measure.Fingerprint());
  const BuildResult per_frame = BuildCorpus(manifest, frames);
  const BuildResult per_field = BuildCorpus(manifest, fields);
  ASSERT_EQ(per_frame.used, 1) << (per_frame.bad_lines.empty() ? "" : per_frame.bad_lines[0].reason);
  ASSERT_EQ(per_field.used, 1) << (per_field.bad_lines.empty() ? "" : per_field.bad_lines[0].reason);
  EXPECT_EQ(per_field.measured, 1);  // not the per-frame entry from the cache
  const std::vector<double>& a = per_frame.corpus.recordings[0].times_ms;
  const std::vector<double>& b = per_field.corpus.recordings[0].times_ms;
  ASSERT_GE(a.size(), 4u);
  ASSERT_EQ(b.size(), 2 * a.size());
  EXPECT_NEAR(b[1] - b[0], 0.5 * (a[1] - a[0]), 1e-6);
  EXPECT_DOUBLE_EQ(b[0], a[0]);
  EXPECT_GT(per_field.corpus.recordings[0].ValidCount(), static_cast<long>(per_frame.corpus.recordings[0].ValidCount()));
  // The reader's word that it deinterlaced reaches the user of the corpus.
  ASSERT_FALSE(per_frame.outcomes[0].notes.empty());
  EXPECT_NE(per_frame.outcomes[0].notes[0].find("interlaced"), std::string::npos) << per_frame.outcomes[0].notes[0];
}

// A track's notes (here the frames where the mouth was lost: a rendered recording with
// four frames painted over) are the outcome's, measured now or read back from the cache;
// a clean recording has none.
TEST_F(VideoCorpus, WhatATrackAsksAPersonToCheckIsReportedFreshOrCached) {
  if (std::system("ffmpeg -version > /dev/null 2>&1") != 0) GTEST_SKIP() << "ffmpeg not installed";
  const std::string d = Corpus();
  Derive("-vf \"drawbox=x=0:y=0:w=iw:h=ih:color=gray:t=fill:enable='between(n,5,8)'\" -c:v libx264 -crf 18",
         "covered_a1.mp4");
  io::WriteFileAtomically(d + "/covered.tsv", "final_a1.mp4\ta1\ncovered_a1.mp4\ta1\n");
  const pipeline::Manifest manifest = ReadManifest(d + "/covered.tsv");
  dvm::testing::TempDir cache;
  BuildOptions options;
  options.cache_dir = cache.path().string();
  const BuildResult fresh = BuildCorpus(manifest, options);
  ASSERT_EQ(fresh.used, 2) << (fresh.bad_lines.empty() ? "" : fresh.bad_lines[0].reason);
  EXPECT_TRUE(fresh.outcomes[0].notes.empty()) << fresh.outcomes[0].notes[0];
  const std::vector<std::string>& notes = fresh.outcomes[1].notes;
  EXPECT_EQ(fresh.outcomes[1].lost_frames, 4);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("covered_a1.mp4"), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("lost on 4 of "), std::string::npos) << notes[0];
  const BuildResult cached = BuildCorpus(manifest, options);
  EXPECT_EQ(cached.measured, 0);
  EXPECT_TRUE(cached.outcomes[0].notes.empty());
  EXPECT_EQ(cached.outcomes[1].notes, notes);
}

TEST_F(VideoCorpus, CacheResumesRerunsOnlyWhatIsMissingAndGivesTheSameCorpus) {
  dvm::testing::TempDir cache;
  const pipeline::Manifest manifest = ReadManifest(ManifestPath());
  BuildOptions options;
  options.cache_dir = cache.path().string();
  const BuildResult first = BuildCorpus(manifest, options);
  ASSERT_EQ(first.used, 3);
  EXPECT_EQ(first.measured, 3);
  EXPECT_EQ(FilesNamed(options.cache_dir, "entry.json"), 3u);

  const BuildResult again = BuildCorpus(manifest, options);
  EXPECT_EQ(again.measured, 0);
  EXPECT_EQ(again.cached, 3);
  EXPECT_EQ(CorpusText(again.corpus), CorpusText(first.corpus));
  EXPECT_EQ(again.corpus_sha256, first.corpus_sha256);

  // A run killed before an entry was complete left no entry.json: only that is redone.
  for (const auto& e : fs::recursive_directory_iterator(options.cache_dir)) {
    if (e.path().filename() == "entry.json") {
      fs::remove(e.path());
      break;
    }
  }
  const BuildResult resumed = BuildCorpus(manifest, options);
  EXPECT_EQ(resumed.measured, 1);
  EXPECT_EQ(CorpusText(resumed.corpus), CorpusText(first.corpus));

  // Two jobs, a fresh cache: the same corpus bit for bit, so the same model.
  dvm::testing::TempDir other;
  BuildOptions two = options;
  two.cache_dir = other.path().string();
  two.jobs = 2;
  const BuildResult parallel = BuildCorpus(manifest, two);
  EXPECT_EQ(parallel.measured, 3);
  EXPECT_EQ(CorpusText(parallel.corpus), CorpusText(first.corpus));
  fit::FitOptions fit1, fit2;
  fit1.threads = 1;
  fit2.threads = 2;
  auto model_text = [](fit::FitResult r) {
    for (auto& s : r.model.training->stages) s.seconds = 0.0;
    return io::FormatModel(r.model);
  };
  EXPECT_EQ(model_text(fit::FitModel(first.corpus, model::DefaultModel(), fit1)),
            model_text(fit::FitModel(parallel.corpus, model::DefaultModel(), fit2)));
}

TEST_F(VideoCorpus, ShardsFillTheSharedCacheAndAFinalRunMeasuresNothing) {
  dvm::testing::TempDir cache;
  const pipeline::Manifest manifest = ReadManifest(ManifestPath());
  BuildOptions options;
  options.cache_dir = cache.path().string();
  options.shard_count = 2;
  options.shard_index = 0;
  const BuildResult one = BuildCorpus(manifest, options);
  options.shard_index = 1;
  const BuildResult two = BuildCorpus(manifest, options);
  EXPECT_EQ(one.measured + two.measured, 3);
  EXPECT_EQ(one.skipped + two.skipped, 3);
  EXPECT_GT(one.measured, 0);
  EXPECT_GT(two.measured, 0);
  options.shard_count = 1;
  options.shard_index = 0;
  const BuildResult final_run = BuildCorpus(manifest, options);
  EXPECT_EQ(final_run.measured, 0);
  EXPECT_EQ(final_run.used, 3);
}

TEST_F(VideoCorpus, AChangedVideoIsMeasuredAgainAndAFailureIsCached) {
  dvm::testing::TempDir cache;
  const std::string d = Corpus();
  fs::copy_file(d + "/final_a1.mp4", d + "/changing.mp4", fs::copy_options::overwrite_existing);
  io::WriteFileAtomically(d + "/changing.tsv", "changing.mp4\ta1\n");
  BuildOptions options;
  options.cache_dir = cache.path().string();
  EXPECT_EQ(BuildCorpus(ReadManifest(d + "/changing.tsv"), options).measured, 1);
  EXPECT_EQ(BuildCorpus(ReadManifest(d + "/changing.tsv"), options).measured, 0);
  fs::copy_file(d + "/final_o1.mp4", d + "/changing.mp4", fs::copy_options::overwrite_existing);
  // Same transcript, other content (o1 spoken): a new key, measured again.
  const BuildResult changed = BuildCorpus(ReadManifest(d + "/changing.tsv"), options);
  EXPECT_EQ(changed.measured, 1);
  // A video whose content fails (no face) is cached as a failure and reported again
  // without measuring; a file that cannot be opened is not cached (tried again).
  fs::copy_file(d + "/noface.mp4", d + "/changing.mp4", fs::copy_options::overwrite_existing);
  const BuildResult failed = BuildCorpus(ReadManifest(d + "/changing.tsv"), options);
  ASSERT_EQ(failed.failed, 1);
  EXPECT_EQ(FilesNamed(options.cache_dir, "failure.txt"), 1u);
  const BuildResult failed_again = BuildCorpus(ReadManifest(d + "/changing.tsv"), options);
  ASSERT_EQ(failed_again.failed, 1);
  EXPECT_TRUE(failed_again.outcomes[0].cached);
  EXPECT_EQ(failed_again.bad_lines[0].reason, failed.bad_lines[0].reason);
  BuildOptions retry = options;
  retry.retry_failed = true;
  const BuildResult retried = BuildCorpus(ReadManifest(d + "/changing.tsv"), retry);
  EXPECT_FALSE(retried.outcomes[0].cached);
  EXPECT_EQ(retried.failed, 1);
  {
    std::ofstream(d + "/changing.mp4", std::ios::binary) << "not a video";
  }
  EXPECT_EQ(BuildCorpus(ReadManifest(d + "/changing.tsv"), options).failed, 1);
  EXPECT_EQ(FilesNamed(options.cache_dir, "failure.txt"), 1u);
}

// Tracks from several starts (--starts) reach the measuring, and are cached apart from
// the single start's; the single start's key is as it was before there were starts.
TEST_F(VideoCorpus, SeveralStartsAreMeasuredWithTheirMeanAndCachedApart) {
  const pipeline::Manifest manifest = ReadManifest(ManifestPath());
  const ManifestEntry& entry = manifest.entries.front();
  MeasureOptions three;
  three.starts = 3;
  EXPECT_EQ(MeasureOptions{}.Fingerprint().find("starts"), std::string::npos);
  EXPECT_NE(three.Fingerprint(), MeasureOptions{}.Fingerprint());

  tracking::TrackVideoOptions track;
  track.input = entry.video_path;
  track.starts = 3;
  const std::string mean_track = io::FormatTrack(tracking::TrackVideo(track).track);
  EXPECT_EQ(MeasureVideo(entry, three).track_csv, mean_track);
  EXPECT_NE(MeasureVideo(entry, {}).track_csv, mean_track);

  dvm::testing::TempDir cache;
  BuildOptions one_start;
  one_start.cache_dir = cache.path().string();
  BuildOptions three_starts = one_start;
  three_starts.measure = three;
  EXPECT_EQ(BuildCorpus(manifest, one_start).measured, 3);
  EXPECT_EQ(BuildCorpus(manifest, three_starts).measured, 3);
  EXPECT_EQ(BuildCorpus(manifest, one_start).measured, 0);
  EXPECT_EQ(BuildCorpus(manifest, three_starts).measured, 0);

  BuildOptions ten = one_start;
  ten.measure.starts = tracking::kMaxStarts + 1;
  EXPECT_FALSE(ten.IsValid(nullptr));
}

}  // namespace
}  // namespace dvm::pipeline
