dvm_add_test(NAME io
  SOURCES atomic_file_test.cpp curve_csv_test.cpp labels_test.cpp model_json_test.cpp
  LIBS dvm::io)
