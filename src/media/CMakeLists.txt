# FFmpeg plumbing shared by the media readers and writers (audio, tracking, render).
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale libswresample)
add_library(dvm_media STATIC
  av_error.cpp
  frame_converter.cpp
  v4l2_source.cpp
  video_reader.cpp
  video_writer.cpp
)
add_library(dvm::media ALIAS dvm_media)
target_include_directories(dvm_media PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(dvm_media PUBLIC PkgConfig::LIBAV)
dvm_target_defaults(dvm_media)
