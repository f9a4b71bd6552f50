find_package(GTest REQUIRED)
include(GoogleTest)

# Real-media tests read ../shared/media beside the checkout and skip when it is absent.
get_filename_component(DVM_SHARED_MEDIA "${PROJECT_SOURCE_DIR}/../shared/media" ABSOLUTE)

# dvm_add_test(NAME module SOURCES file… LIBS target…) → one gtest executable per module
function(dvm_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${ARG_NAME}_tests ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME}_tests PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${ARG_NAME}_tests PRIVATE
    DVM_SHARED_MEDIA="${DVM_SHARED_MEDIA}"
    DVM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DVM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  dvm_target_defaults(${ARG_NAME}_tests)
  gtest_discover_tests(${ARG_NAME}_tests DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "DVM_SHARED_MEDIA=${DVM_SHARED_MEDIA}")
endfunction()

foreach(module model io media speech audio tracking render fit plot pipeline apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
