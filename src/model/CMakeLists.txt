# The DB-DVM itself: standard library only, templated on the scalar.
add_library(dvm_model STATIC
  curve_blender.cpp
  default_model.cpp
  fast_math.cpp
  mandarin_finals.cpp
  normalisation.cpp
  pinyin.cpp
  synthesis.cpp
  timeline.cpp
  utterance_input.cpp
  viseme_model.cpp
)
add_library(dvm::model ALIAS dvm_model)
target_include_directories(dvm_model PUBLIC ${PROJECT_SOURCE_DIR}/src)
dvm_target_defaults(dvm_model)
# The batch kernels use comparisons as selects; without trapping-math the compiler may
# if-convert and vectorise them (no floating-point exception is ever inspected in dvm).
set_source_files_properties(fast_math.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-ffp-contract=fast")
