# dvm track: the lip tracker over a video file, pipe, FIFO or V4L2 camera.
if(TARGET dvm::tracking)
  dvm_add_command(NAME track SOURCES track_command.cpp LIBS dvm_app_video dvm::tracking dvm::io)
endif()
