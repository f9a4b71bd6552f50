# One static library per folder; dependencies flow model → io → (audio, media, tracking,
# render, fit, plot) → apps.

# dvm_add_library(NAME module SOURCES file…) → the static library dvm_<module>, also known
# as dvm::<module>, with src/ on its public include path and the project's warnings; the
# module's own CMakeLists links what it needs.
function(dvm_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES" ${ARGN})
  add_library(dvm_${ARG_NAME} STATIC ${ARG_SOURCES})
  add_library(dvm::${ARG_NAME} ALIAS dvm_${ARG_NAME})
  target_include_directories(dvm_${ARG_NAME} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  dvm_target_defaults(dvm_${ARG_NAME})
endfunction()

add_subdirectory(model)
add_subdirectory(io)
foreach(module media speech audio tracking render fit plot pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
