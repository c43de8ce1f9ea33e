# PAPERCRAFT_FUZZ=ON (a separate build directory configured with clang, scripts/fuzz): the
# libFuzzer targets of tests/fuzz, with AddressSanitizer and UndefinedBehaviorSanitizer
# (docs/reliability.md). The libraries the targets use (common, model, sim) are compiled with
# coverage instrumentation and both sanitizers; the other modules are configured but never built
# there, since the fuzz targets depend on none of them.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PAPERCRAFT_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang (scripts/fuzz does)")
endif()

# Any undefined behaviour stops the run (a finding) instead of printing and going on.
set(PAPERCRAFT_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer)

# papercraft_fuzz_instrument(TARGET...): coverage for libFuzzer and both sanitizers.
function(papercraft_fuzz_instrument)
  foreach(target IN LISTS ARGN)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link ${PAPERCRAFT_FUZZ_SANITIZERS})
    target_link_options(${target} INTERFACE ${PAPERCRAFT_FUZZ_SANITIZERS})
  endforeach()
endfunction()
