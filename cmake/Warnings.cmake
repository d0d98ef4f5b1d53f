# A curated list of warnings, as errors, for floorcast's own code (never for dependencies,
# whose headers are included as SYSTEM).
function(floorcast_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Werror
    -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough -Wmisleading-indentation
    # g++ only; clang (make fuzz) refuses unknown warning options.
    "$<$<CXX_COMPILER_ID:GNU>:-Wduplicated-cond;-Wlogical-op;-Wno-error=maybe-uninitialized>"
    # clang's -Wdouble-promotion also flags a float stored into a double (`double r = v[i]` of
    # a float vector), which g++ does not: the code is kept clean for g++, and clang builds
    # only the fuzzers, so there it warns without stopping the build.
    "$<$<CXX_COMPILER_ID:Clang>:-Wno-error=double-promotion>")
endfunction()
