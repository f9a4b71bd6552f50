# End-to-end checks of the dvm programs: exit codes, messages, outputs.
dvm_add_test(NAME apps SOURCES cli_test.cpp LIBS dvm::io)
add_dependencies(apps_tests dvm dvm-synth)
if(TARGET dvm-plot)
  add_dependencies(apps_tests dvm-plot)
endif()
