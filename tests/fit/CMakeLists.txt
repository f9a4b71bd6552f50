dvm_add_test(NAME fit
  SOURCES
    curve_cost_test.cpp
    fit_problem_test.cpp
    gradient_descent_test.cpp
    model_blocks_test.cpp
    model_evaluation_test.cpp
    recording_test.cpp
    staged_fitter_test.cpp
    synthetic_corpus.cpp
    target_uncertainty_test.cpp
  LIBS dvm::fit dvm::model dvm::io)
