# Sanitizers, chosen with -DKEYRAY_SANITIZE=address,undefined (or thread), the way pbrt-v4's
# add_sanitizers and Mitsuba 3's MI_SANITIZE_* options do it: one cache string, checked here, whose flags
# go on every target's compile and link lines (libraries, executables and tests alike, so that
# instrumented and uninstrumented code never mix inside keyray).
#
#   address    AddressSanitizer (out-of-bounds, use-after-free, leaks through LeakSanitizer)
#   undefined  UndefinedBehaviorSanitizer; a finding aborts (-fno-sanitize-recover) so that a test fails
#   thread     ThreadSanitizer; cannot be combined with address
#
# The runtime options (ASAN_OPTIONS, UBSAN_OPTIONS) are set for every test below, so that plain ctest in
# such a build folder runs as `make test-sanitize` does.

set(KEYRAY_SANITIZE "" CACHE STRING "Sanitizers, comma-separated: address, undefined, thread (thread excludes address)")

set(KEYRAY_SANITIZERS "")
set(KEYRAY_SANITIZER_FLAGS "")
string(REPLACE "," ";" _keyray_requested "${KEYRAY_SANITIZE}")
foreach(name IN LISTS _keyray_requested)
  string(STRIP "${name}" name)
  if(name STREQUAL "")
    continue()
  endif()
  if(NOT name MATCHES "^(address|undefined|thread)$")
    message(FATAL_ERROR "KEYRAY_SANITIZE: unknown sanitizer '${name}' (known: address, undefined, thread)")
  endif()
  list(APPEND KEYRAY_SANITIZERS ${name})
endforeach()
list(REMOVE_DUPLICATES KEYRAY_SANITIZERS)
if("thread" IN_LIST KEYRAY_SANITIZERS AND "address" IN_LIST KEYRAY_SANITIZERS)
  message(FATAL_ERROR "KEYRAY_SANITIZE: thread cannot be combined with address (the two runtimes both own the shadow memory)")
endif()

if(KEYRAY_SANITIZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "KEYRAY_SANITIZE needs GCC or Clang, not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  list(JOIN KEYRAY_SANITIZERS "," _keyray_joined)
  set(_keyray_flags -fsanitize=${_keyray_joined} -fno-omit-frame-pointer)
  if("undefined" IN_LIST KEYRAY_SANITIZERS)
    list(APPEND _keyray_flags -fno-sanitize-recover=undefined)
  endif()
  add_compile_options(${_keyray_flags})
  add_link_options(${_keyray_flags})
  # Programs built against these (instrumented) libraries outside this build, like the package tests'
  # consumer projects, must link the sanitizer runtimes too
  list(JOIN _keyray_flags " " KEYRAY_SANITIZER_FLAGS)
  # GCC's manual: "sanitizers tend to increase the rate of false positive warnings, most notably those
  # around -Wmaybe-uninitialized". Seen here inside libstdc++'s <regex> (from src/io/sequence.cpp),
  # never in a build without sanitizers, where the warning stays on.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  message(STATUS "keyray: sanitizers ${_keyray_joined}")
endif()

# The sanitizer runtimes' options for the tests, written to a file that CTest reads before it runs any
# test: every test, and every keyray process a test starts, inherits them. A variable the caller has set
# is left alone (ASAN_OPTIONS=... ctest overrides). A finding aborts (abort_on_error), so that it can
# never pass for one of the exit codes keyray's tests expect (1 for a failed comparison, 64-74).
if(KEYRAY_SANITIZERS)
  set(script "# Written by cmake/Sanitizers.cmake\n")
  macro(keyray_default_env variable value)
    string(APPEND script "if(NOT DEFINED ENV{${variable}})\n  set(ENV{${variable}} \"${value}\")\nendif()\n")
  endmacro()
  if("address" IN_LIST KEYRAY_SANITIZERS)
    # new_delete_type_mismatch=0: OpenImageIO 2.4's own TextureSystem::destroy deletes its 184-byte
    # implementation through the 1-byte base class (a sized delete of the wrong type, inside the
    # library, reported at every renderer with textures' end); keyray's code has no such delete
    keyray_default_env(ASAN_OPTIONS "detect_leaks=1:halt_on_error=1:abort_on_error=1:strict_string_checks=1:check_initialization_order=1:detect_stack_use_after_return=1:new_delete_type_mismatch=0")
    # Assimp's own leaks when it refuses a file (cmake/lsan-assimp.supp)
    keyray_default_env(LSAN_OPTIONS "suppressions=${PROJECT_SOURCE_DIR}/cmake/lsan-assimp.supp:print_suppressions=0")
  endif()
  if("undefined" IN_LIST KEYRAY_SANITIZERS)
    keyray_default_env(UBSAN_OPTIONS "print_stacktrace=1:halt_on_error=1:abort_on_error=1")
  endif()
  if("thread" IN_LIST KEYRAY_SANITIZERS)
    keyray_default_env(TSAN_OPTIONS "halt_on_error=1:abort_on_error=1:second_deadlock_stack=1")
  endif()
  file(WRITE ${PROJECT_BINARY_DIR}/sanitizer-environment.cmake "${script}")
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY TEST_INCLUDE_FILES ${PROJECT_BINARY_DIR}/sanitizer-environment.cmake)
endif()
