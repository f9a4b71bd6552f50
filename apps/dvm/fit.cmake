# dvm train, dvm eval, dvm batch (issue 6): thin commands over dvm::pipeline and dvm::fit.
if(TARGET dvm::pipeline)
  add_library(dvm_app_fit STATIC fit_options.cpp)
  target_link_libraries(dvm_app_fit PUBLIC dvm_app_common dvm_app_video dvm::pipeline dvm::fit PRIVATE dvm::io)
  dvm_target_defaults(dvm_app_fit)
  dvm_add_command(NAME train SOURCES train_command.cpp LIBS dvm_app_fit dvm::pipeline dvm::media)
  dvm_add_command(NAME batch SOURCES batch_command.cpp LIBS dvm_app_fit dvm::pipeline dvm::media)
  dvm_add_command(NAME eval SOURCES eval_command.cpp LIBS dvm_app_fit dvm::pipeline dvm::io dvm::media)
endif()
