# dvm segment: syllables and initial/final cuts of a recording's audio.
if(TARGET dvm::audio)
  dvm_add_command(NAME segment SOURCES segment_command.cpp LIBS dvm::audio dvm::io)
endif()
