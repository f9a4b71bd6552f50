dvm_add_test(NAME pipeline
  SOURCES
    commands_test.cpp
    content_hash_test.cpp
    corpus_builder_test.cpp
    evaluation_report_test.cpp
    manifest_test.cpp
    pair_corpus.cpp
    video_corpus_test.cpp
  LIBS dvm::pipeline dvm::render dvm::media dvm::fit dvm::io dvm::model nlohmann_json::nlohmann_json)
foreach(command train eval batch)
  if(TARGET dvm-${command})
    add_dependencies(pipeline_tests dvm dvm-${command})
  endif()
endforeach()
