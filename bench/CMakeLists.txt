# Benchmarks print their figures; none of them is a test.
function(dvm_add_bench)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(bench_${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(bench_${ARG_NAME} PRIVATE ${ARG_LIBS})
  dvm_target_defaults(bench_${ARG_NAME})
endfunction()

dvm_add_bench(NAME synth SOURCES synth_bench.cpp LIBS dvm::model)
dvm_add_bench(NAME startup SOURCES startup_bench.cpp)
add_dependencies(bench_startup dvm dvm-synth)

foreach(extra audio render tracking fit)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${extra}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${extra}.cmake)
  endif()
endforeach()
