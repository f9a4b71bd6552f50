# Audio: reading any recording's audio (libsndfile, libav*), short-time energy and
# zero-crossing features, syllable and initial/final segmentation.
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
add_library(dvm_audio STATIC
  audio_source.cpp
  av_audio_source.cpp
  energy_segmenter.cpp
  syllable_splitter.cpp
  features.cpp
  segment_recording.cpp
  syllable_corpus.cpp
  sndfile_audio_source.cpp
)
add_library(dvm::audio ALIAS dvm_audio)
target_include_directories(dvm_audio PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(dvm_audio PUBLIC dvm::model PRIVATE dvm::io dvm::media PkgConfig::SNDFILE)
dvm_target_defaults(dvm_audio)
