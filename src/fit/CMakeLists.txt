# Learning the DB-DVM parameters: staged Ceres fitting (and the paper's gradient descent),
# evaluation of a model against tracked curves. The only module that includes Ceres.
find_package(Ceres REQUIRED)
dvm_add_library(NAME fit SOURCES
  compiled_corpus.cpp
  fit_problem.cpp
  gradient_descent.cpp
  model_blocks.cpp
  model_evaluation.cpp
  recording.cpp
  staged_fitter.cpp
  target_uncertainty.cpp
)
# fit_problem.h and curve_cost.h show Ceres types.
target_link_libraries(dvm_fit PUBLIC dvm::model dvm::io Ceres::ceres)
# Under AddressSanitizer Eigen stops trusting malloc's 16-byte alignment (Eigen/src/Core/
# util/Memory.h) and frees through its own aligned allocator, while the (unsanitized)
# Ceres library allocates with plain malloc: Eigen objects made in Ceres and freed here
# (GradientChecker results) would then be freed wrongly. Keep the library's convention.
if(DVM_SANITIZE)
  target_compile_definitions(dvm_fit PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
