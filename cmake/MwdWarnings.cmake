# Warnings of STYLE.md for every project target; -Werror when MWD_WERROR is on (CI).
add_library(mwd_warnings INTERFACE)
target_compile_options(mwd_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                              $<$<BOOL:${MWD_WERROR}>:-Werror>)
if(MWD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# mwd_target_defaults(target): the project warnings for one target.
function(mwd_target_defaults target)
  target_link_libraries(${target} PRIVATE mwd_warnings)
endfunction()
