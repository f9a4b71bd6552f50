# Syllable segmentation against Praat on a corpus built from gcin-voice (issue 3).
if(TARGET dvm::audio)
  dvm_add_bench(NAME audio_segment SOURCES audio_segment_bench.cpp
                LIBS dvm::audio dvm::model CLI11::CLI11)
endif()
if(TARGET dvm::audio AND TARGET dvm::speech)
  dvm_add_bench(NAME initial_final SOURCES initial_final_bench.cpp
                LIBS dvm::audio dvm::speech dvm::model CLI11::CLI11)
endif()
