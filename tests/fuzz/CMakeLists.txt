# libFuzzer targets (clang): arbitrary byte strings become grids, cells and options.
foreach(target fuzz_astar fuzz_thinning)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE atstar::core)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
# The core itself is instrumented too, so coverage guides the fuzzer into it.
target_compile_options(atstar_core PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
