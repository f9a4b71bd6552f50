# Synthetic renders with known truth: the mouth drawer, the face scene, video + truth
# output, and the espeak-ng corpus. OpenCV (core, imgproc) stays inside the .cpp files.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
pkg_check_modules(RENDER_SNDFILE REQUIRED IMPORTED_TARGET sndfile)
add_library(dvm_render STATIC
  corpus_renderer.cpp
  coverage_raster.cpp
  face_scene.cpp
  mouth_geometry.cpp
  mouth_painter.cpp
  sound_file.cpp
  video_renderer.cpp
)
add_library(dvm::render ALIAS dvm_render)
target_include_directories(dvm_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(dvm_render
  PUBLIC dvm::media dvm::model dvm::io dvm::speech
  PRIVATE opencv_core opencv_imgproc PkgConfig::RENDER_SNDFILE)
dvm_target_defaults(dvm_render)
