# Our own targets build with strict warnings.
function(salamander_strict target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()
