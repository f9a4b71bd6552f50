# Speech with known phone times: espeak-ng's Mandarin voice and its phoneme events.
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)
add_library(dvm_speech STATIC
  espeak_synthesizer.cpp
)
add_library(dvm::speech ALIAS dvm_speech)
target_include_directories(dvm_speech PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(dvm_speech PUBLIC dvm::model PRIVATE PkgConfig::ESPEAK_NG)
dvm_target_defaults(dvm_speech)
