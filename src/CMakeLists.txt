# One static library per folder; dependencies flow model → io → (audio, media, tracking,
# render, fit, plot) → apps.
add_subdirectory(model)
add_subdirectory(io)
foreach(module media speech audio tracking render fit plot pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
