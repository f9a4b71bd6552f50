# Figures as PNG. Only OpenCV's core, imgproc and imgcodecs: every component linked costs
# start-up time.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(dvm_plot STATIC
  figure.cpp
  measured.cpp
  segmentation_plot.cpp
  utterance_plot.cpp
)
add_library(dvm::plot ALIAS dvm_plot)
target_include_directories(dvm_plot PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(dvm_plot PUBLIC dvm::model dvm::io dvm::audio PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
dvm_target_defaults(dvm_plot)
