# A curated list of warnings, as errors, for floorcast's own code (never for dependencies,
# whose headers are included as SYSTEM).
function(floorcast_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Werror
    -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough -Wmisleading-indentation
    # g++ only; clang (make fuzz) refuses unknown warning options.
    "$<$<CXX_COMPILER_ID:GNU>:-Wduplicated-cond;-Wlogical-op;-Wno-error=maybe-uninitialized>")
endfunction()
