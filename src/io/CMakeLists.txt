# File formats: model JSON, labels (TextGrid, Audacity), curve and track CSV; atomic writes.
add_library(dvm_io STATIC
  atomic_file.cpp
  curve_csv.cpp
  labels.cpp
  model_json.cpp
)
add_library(dvm::io ALIAS dvm_io)
target_link_libraries(dvm_io PUBLIC dvm::model PRIVATE nlohmann_json::nlohmann_json)
dvm_target_defaults(dvm_io)
