# Speech with known phone times: espeak-ng's Mandarin voice and its phoneme events.
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)
dvm_add_library(NAME speech SOURCES
  espeak_synthesizer.cpp
)
target_link_libraries(dvm_speech PUBLIC dvm::model PRIVATE PkgConfig::ESPEAK_NG)
