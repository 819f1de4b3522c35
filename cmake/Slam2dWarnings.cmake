# SPDX-License-Identifier: MIT
# Warnings for slam2d's own targets only (third-party headers are included as SYSTEM).
function(slam2d_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(SLAM2D_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
