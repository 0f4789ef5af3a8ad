# Our own targets build with strict warnings.
function(salamander_strict target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
  if(SALAMANDER_SANITIZE)
    # GCC 12's flow warnings misfire under -fsanitize (std::regex, std::function): keep them
    # errors in the normal build only.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized -Wno-array-bounds)
  endif()
endfunction()
