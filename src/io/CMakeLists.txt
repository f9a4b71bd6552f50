# File formats: model JSON, labels (TextGrid, Audacity), curve and track CSV; atomic writes.
dvm_add_library(NAME io SOURCES
  atomic_file.cpp
  curve_csv.cpp
  json_text.cpp
  labels.cpp
  model_json.cpp
)
target_link_libraries(dvm_io PUBLIC dvm::model PRIVATE nlohmann_json::nlohmann_json)
