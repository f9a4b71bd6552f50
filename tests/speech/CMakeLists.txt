dvm_add_test(NAME speech SOURCES espeak_synthesizer_test.cpp LIBS dvm::speech dvm::model)
