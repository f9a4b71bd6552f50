find_package(Ceres REQUIRED)
# The model tests differentiate the model code with ceres::Jet (header use only); the
# library itself never includes Ceres.
dvm_add_test(NAME model
  SOURCES blend_test.cpp blend_jet_test.cpp curve_blender_test.cpp pinyin_test.cpp synthesis_test.cpp viseme_model_test.cpp
  LIBS dvm::model Ceres::ceres)
