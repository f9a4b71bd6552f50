dvm_add_test(NAME audio
  SOURCES
    audio_source_test.cpp
    energy_segmenter_test.cpp
    features_test.cpp
    segment_recording_test.cpp
    syllable_corpus_test.cpp
    syllable_splitter_test.cpp
  LIBS dvm::audio dvm::io dvm::model)
