# Audio: reading any recording's audio (libsndfile, libav*), short-time energy and
# zero-crossing features, syllable and initial/final segmentation.
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
dvm_add_library(NAME audio SOURCES
  audio_source.cpp
  av_audio_source.cpp
  energy_segmenter.cpp
  features.cpp
  segment_recording.cpp
  sndfile_audio_source.cpp
  syllable_corpus.cpp
  syllable_splitter.cpp
)
target_link_libraries(dvm_audio PUBLIC dvm::model PRIVATE dvm::io dvm::media PkgConfig::SNDFILE)
