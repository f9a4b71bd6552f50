# Figures as PNG. Only OpenCV's core, imgproc and imgcodecs: every component linked costs
# start-up time.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
dvm_add_library(NAME plot SOURCES
  figure.cpp
  measured.cpp
  segmentation_plot.cpp
  utterance_plot.cpp
)
target_link_libraries(dvm_plot PUBLIC dvm::model dvm::io dvm::audio PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
