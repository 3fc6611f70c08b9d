# Project-wide compile flags: warnings as errors for cdik's own code (never for generated code),
# and the ASan/UBSan option.
function(cdik_strict_warnings target)
  # GCC 12 reports -Wmaybe-uninitialized inside Eigen's vectorised kernels for fixed-capacity matrices at -O2+
  # (false positives in Eigen's own headers); it stays a warning, never an error.
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror -Wno-error=maybe-uninitialized)
endfunction()

if(CDIK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
