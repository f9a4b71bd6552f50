# FFmpeg plumbing shared by the media readers and writers (audio, tracking, render).
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale libswresample)
# libavfilter (the deinterlacer) is loaded when a video turns out to be interlaced, not
# linked: its headers only (avfilter_library.h).
pkg_check_modules(LIBAVFILTER REQUIRED libavfilter)
dvm_add_library(NAME media SOURCES
  av_error.cpp
  avfilter_library.cpp
  capture_frames.cpp
  deinterlacer.cpp
  frame_converter.cpp
  v4l2_source.cpp
  video_reader.cpp
  video_writer.cpp
)
target_link_libraries(dvm_media PUBLIC PkgConfig::LIBAV PRIVATE ${CMAKE_DL_LIBS})
target_include_directories(dvm_media PRIVATE ${LIBAVFILTER_INCLUDE_DIRS})
