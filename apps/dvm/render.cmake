# dvm render and dvm render-corpus (issue 4): thin commands over dvm::render.
if(TARGET dvm::render)
  add_library(dvm_app_render STATIC render_options.cpp)
  target_link_libraries(dvm_app_render PUBLIC dvm_app_common dvm::render)
  dvm_target_defaults(dvm_app_render)
  dvm_add_command(NAME render SOURCES render_command.cpp
    LIBS dvm_app_render dvm_app_utterance dvm::render dvm::io)
  dvm_add_command(NAME render-corpus SOURCES render_corpus_command.cpp
    LIBS dvm_app_render dvm::render dvm::io)
endif()
