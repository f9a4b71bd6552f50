# The training pipeline: corpus manifests, per-recording measuring (tracking the video,
# segmenting the audio), the content-addressed measurement cache, and the corpus the
# fitter learns from; evaluation reports.
if(NOT (TARGET dvm::fit AND TARGET dvm::tracking AND TARGET dvm::audio))
  return()
endif()
find_package(Threads REQUIRED)
add_library(dvm_pipeline STATIC
  content_hash.cpp
  corpus_builder.cpp
  error_text.cpp
  evaluation_report.cpp
  json_text.cpp
  manifest.cpp
)
add_library(dvm::pipeline ALIAS dvm_pipeline)
target_include_directories(dvm_pipeline PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(dvm_pipeline PUBLIC dvm::fit dvm::tracking dvm::audio dvm::io dvm::model
  PRIVATE Threads::Threads)
dvm_target_defaults(dvm_pipeline)
