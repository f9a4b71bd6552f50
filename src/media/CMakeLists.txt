# FFmpeg plumbing shared by the media readers and writers (audio, tracking, render).
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavfilter libavutil libswscale libswresample)
dvm_add_library(NAME media SOURCES
  av_error.cpp
  capture_frames.cpp
  deinterlacer.cpp
  frame_converter.cpp
  v4l2_source.cpp
  video_reader.cpp
  video_writer.cpp
)
target_link_libraries(dvm_media PUBLIC PkgConfig::LIBAV)
