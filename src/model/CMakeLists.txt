# The DB-DVM itself: standard library only, templated on the scalar.
dvm_add_library(NAME model SOURCES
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
# The batch kernels use comparisons as selects; without trapping-math the compiler may
# if-convert and vectorise them (no floating-point exception is ever inspected in dvm).
set_source_files_properties(fast_math.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-ffp-contract=fast")
