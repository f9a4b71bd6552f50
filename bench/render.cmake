# Rendering speed (issue 4): frames/s of dvm render at 360×288, with encoding.
if(TARGET dvm::render)
  dvm_add_bench(NAME render SOURCES render_bench.cpp LIBS dvm::render dvm::model)
endif()
