# bench_tracking: the tracker's accuracy tables on drawn mouths (tests/tracking/drawn_mouth:
# splines and ellipses) and on `dvm render`'s own mouths, speed end to end on GRID against
# `ffmpeg -threads 1` decoding, per-frame work on a live 25 fps FIFO, and memory against
# input length.
if(TARGET dvm::tracking AND TARGET dvm::render)
  dvm_add_bench(NAME tracking
    SOURCES tracking_bench.cpp ${PROJECT_SOURCE_DIR}/tests/tracking/drawn_mouth.cpp
    LIBS dvm::tracking dvm::render dvm::media dvm::io)
  target_include_directories(bench_tracking PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  get_filename_component(DVM_BENCH_MEDIA "${PROJECT_SOURCE_DIR}/../shared/media" ABSOLUTE)
  target_compile_definitions(bench_tracking PRIVATE DVM_SHARED_MEDIA="${DVM_BENCH_MEDIA}")
endif()
