# `dvm` is a small dispatcher that runs `dvm-<command>` from its own folder, git-style, so
# each command links only what it uses and `dvm help` / `dvm synth` start in milliseconds.
add_library(dvm_app_common STATIC command_main.cpp)
target_include_directories(dvm_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dvm_app_common PUBLIC CLI11::CLI11)
dvm_target_defaults(dvm_app_common)

add_executable(dvm dvm.cpp)
dvm_target_defaults(dvm)

# dvm_add_command(NAME name SOURCES file… LIBS target…) → executable dvm-<name>
function(dvm_add_command)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(dvm-${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(dvm-${ARG_NAME} PRIVATE dvm_app_common ${ARG_LIBS})
  dvm_target_defaults(dvm-${ARG_NAME})
endfunction()

# --deinterlace and --starts, for the commands that read video and track it.
if(TARGET dvm::tracking)
  add_library(dvm_app_video STATIC video_options.cpp)
  target_link_libraries(dvm_app_video PUBLIC dvm_app_common dvm::media dvm::tracking)
  dvm_target_defaults(dvm_app_video)
endif()

add_library(dvm_app_utterance STATIC utterance_options.cpp)
target_link_libraries(dvm_app_utterance PUBLIC dvm_app_common dvm::model PRIVATE dvm::io)
dvm_target_defaults(dvm_app_utterance)

dvm_add_command(NAME synth SOURCES synth_command.cpp LIBS dvm_app_utterance dvm::io)
dvm_add_command(NAME model SOURCES model_command.cpp LIBS dvm::io)
if(TARGET dvm::plot)
  dvm_add_command(NAME plot SOURCES plot_command.cpp LIBS dvm_app_utterance dvm::plot dvm::io)
endif()

# Commands of other modules add themselves here, guarded by their library target.
foreach(extra segment render tracking fit)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${extra}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${extra}.cmake)
  endif()
endforeach()
