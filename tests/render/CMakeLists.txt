dvm_add_test(NAME render
  SOURCES
    av_probe.cpp
    corpus_renderer_test.cpp
    coverage_raster_test.cpp
    face_scene_test.cpp
    mouth_geometry_test.cpp
    mouth_painter_test.cpp
    video_renderer_test.cpp
    video_writer_test.cpp
  LIBS dvm::render dvm::media dvm::io dvm::model)
