# Warnings and sanitizers, applied per target through dvm_target_defaults(), never globally.
add_library(dvm_build_flags INTERFACE)
add_library(dvm::build_flags ALIAS dvm_build_flags)
target_compile_options(dvm_build_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Wunused
  -Woverloaded-virtual -Wnull-dereference -Wformat=2)
target_compile_definitions(dvm_build_flags INTERFACE DVM_VERSION="${PROJECT_VERSION}")
if(DVM_SANITIZE)
  target_compile_options(dvm_build_flags INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(dvm_build_flags INTERFACE -fsanitize=address,undefined)
endif()

function(dvm_target_defaults target)
  target_link_libraries(${target} PRIVATE dvm::build_flags)
endfunction()
