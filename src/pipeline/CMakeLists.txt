# The training pipeline: corpus manifests, per-recording measuring (tracking the video,
# segmenting the audio), the content-addressed measurement cache, and the corpus the
# fitter learns from; evaluation reports.
if(NOT (TARGET dvm::fit AND TARGET dvm::tracking AND TARGET dvm::audio))
  return()
endif()
find_package(Threads REQUIRED)
dvm_add_library(NAME pipeline SOURCES
  content_hash.cpp
  corpus_builder.cpp
  error_text.cpp
  evaluation_report.cpp
  manifest.cpp
)
target_link_libraries(dvm_pipeline PUBLIC dvm::fit dvm::tracking dvm::audio dvm::io dvm::model
  PRIVATE Threads::Threads)
