# Warnings are errors in every armsim target (not in consumers of the installed package).
function(armsim_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()
