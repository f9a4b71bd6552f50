# Synthetic renders with known truth: the mouth drawer, the face scene, video + truth
# output, and the espeak-ng corpus. OpenCV (core, imgproc) stays inside the .cpp files.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
pkg_check_modules(RENDER_SNDFILE REQUIRED IMPORTED_TARGET sndfile)
dvm_add_library(NAME render SOURCES
  corpus_renderer.cpp
  coverage_raster.cpp
  face_scene.cpp
  mouth_geometry.cpp
  mouth_painter.cpp
  sound_file.cpp
  video_renderer.cpp
)
target_link_libraries(dvm_render
  PUBLIC dvm::media dvm::model dvm::io dvm::speech
  PRIVATE opencv_core opencv_imgproc PkgConfig::RENDER_SNDFILE)
