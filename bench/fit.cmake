# bench_fit: recovery of a known model from synthetic corpora, the joint pass's effect on
# c, Ceres against the paper's gradient descent, and fitting time for 400 recordings.
if(TARGET dvm::fit)
  dvm_add_bench(NAME fit
    SOURCES fit_bench.cpp ${PROJECT_SOURCE_DIR}/tests/fit/synthetic_corpus.cpp
    LIBS dvm::fit dvm::model dvm::io)
  target_include_directories(bench_fit PRIVATE ${PROJECT_SOURCE_DIR}/tests/fit)
endif()
