# libFuzzer targets (fuzz/), with -DKEYRAY_FUZZ=ON in a build folder of their own (make test-fuzz uses
# build-fuzz/) and Clang: every keyray library is compiled with -fsanitize=fuzzer-no-link,address,undefined
# (coverage for libFuzzer, and the sanitizers that turn a bad read into a finding) and each target links
# -fsanitize=fuzzer,address,undefined. See docs/testing.md, "Fuzzing".
option(KEYRAY_FUZZ "Build the libFuzzer targets in fuzz/ (Clang only; use a build folder of its own)" OFF)

if(KEYRAY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "KEYRAY_FUZZ needs Clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++, not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(KEYRAY_SANITIZE)
    message(FATAL_ERROR "KEYRAY_FUZZ chooses its own sanitizers (address, undefined): leave KEYRAY_SANITIZE empty")
  endif()
  set(KEYRAY_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_compile_options(${KEYRAY_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
  add_link_options(${KEYRAY_FUZZ_FLAGS})
  add_compile_definitions(KEYRAY_DEBUG_CHECKS)
  message(STATUS "keyray: libFuzzer targets with address and undefined sanitizers")
endif()
