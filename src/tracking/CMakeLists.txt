# The lip tracker: face cascade, deformable lip template, colour model, track pipeline.
# OpenCV stays inside this folder (core, imgproc, objdetect only).
find_package(OpenCV REQUIRED COMPONENTS core imgproc objdetect)
dvm_add_library(NAME tracking SOURCES
  contour_refinement.cpp
  lane_pool.cpp
  lip_colour_model.cpp
  lip_template.cpp
  lip_tracker.cpp
  mouth_finder.cpp
  overlay.cpp
  template_fitter.cpp
  template_patch.cpp
  track_video.cpp
)
target_include_directories(dvm_tracking SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(dvm_tracking PUBLIC opencv_core opencv_imgproc opencv_objdetect dvm::io dvm::media)
find_package(Threads REQUIRED)
target_link_libraries(dvm_tracking PRIVATE Threads::Threads)
# The template energies' inner loops take square roots of values known to be >= 0: without
# errno to set, the compiler can vectorise them.
target_compile_options(dvm_tracking PRIVATE -fno-math-errno)
