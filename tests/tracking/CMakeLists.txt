# Tracker tests: drawn mouths with known truth (drawn_mouth.cpp, shared with the bench),
# the mouth finder's start, the frame sources (file, damaged file, pipe, live FIFO), GRID
# when present, and the tracker on `dvm render`'s own faces.
if(TARGET dvm::tracking)
  dvm_add_test(NAME tracking
    SOURCES drawn_mouth.cpp lane_pool_test.cpp lip_colour_model_test.cpp lip_template_test.cpp
            mouth_finder_test.cpp
            overlay_test.cpp
            template_fitter_test.cpp
            template_patch_test.cpp
            track_video_test.cpp
            video_reader_test.cpp
    LIBS dvm::tracking dvm::media dvm::io)
  target_include_directories(tracking_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  # The tracker on `dvm render`'s faces (start, wide-open mouths), when the renderer is built.
  if(TARGET dvm::render)
    target_sources(tracking_tests PRIVATE rendered_mouth_test.cpp)
    target_link_libraries(tracking_tests PRIVATE dvm::render)
  endif()
endif()
