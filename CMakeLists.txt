cmake_minimum_required(VERSION 3.20)
project(keyray VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(KEYRAY_BUILD_TESTS "Build the GoogleTest suites" ON)
option(KEYRAY_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# -DKEYRAY_SANITIZE=address,undefined (or thread): on every target below
include(cmake/Sanitizers.cmake)
# KEYRAY_DCHECK (include/keyray/core/check.hpp): on in Debug and sanitizer builds, compiled out otherwise
if(KEYRAY_SANITIZERS)
  add_compile_definitions(KEYRAY_DEBUG_CHECKS)
else()
  add_compile_definitions($<$<CONFIG:Debug>:KEYRAY_DEBUG_CHECKS>)
endif()

find_package(glm CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(embree 3 CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)
# Debian's OpenImageIO CMake target names OpenCV's include folder; the pkg-config target does not
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

# --- The spline module: its own library, GLM and the standard library only ---
add_library(keyray_anim STATIC
  src/anim/channel.cpp
  src/anim/quaternion_channel.cpp
  src/anim/interpolation.cpp
)
target_include_directories(keyray_anim PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(keyray_anim PUBLIC glm::glm)

# --- Everything but main ---
add_library(keyray STATIC
  src/core/text.cpp
  src/scene/yaml_document.cpp
  src/scene/loader.cpp
  src/scene/snapshot.cpp
  src/scene/channels.cpp
  src/scene/mesh_files.cpp
  src/scene/camera_rigs.cpp
  src/scene/turntable.cpp
  src/scene/gltf_import.cpp
  src/io/image_file.cpp
  src/io/plot.cpp
  src/io/sequence.cpp
  src/io/compare.cpp
  src/io/flip.cpp
  src/io/video.cpp
  src/render/shapes.cpp
  src/render/render_scene.cpp
  src/render/bsdf.cpp
  src/render/lights.cpp
  src/render/integrator.cpp
  src/render/film.cpp
  src/render/renderer.cpp
  src/cli/app.cpp
  src/cli/spline_demo.cpp
  src/cli/scene_commands.cpp
  src/cli/render_command.cpp
  src/cli/compare_command.cpp
  src/cli/video_commands.cpp
)
target_include_directories(keyray PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(keyray PUBLIC keyray_anim CLI11::CLI11 yaml-cpp PkgConfig::OIIO embree TBB::tbb tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF)
target_compile_definitions(keyray PUBLIC KEYRAY_VERSION="${PROJECT_VERSION}")

# --- The thin executable, at build/keyray ---
add_executable(keyray_cli src/main.cpp)
set_target_properties(keyray_cli PROPERTIES OUTPUT_NAME keyray RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(keyray_cli PRIVATE keyray)

if(KEYRAY_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  include(GoogleTest)
  # KEYRAY_DCHECK, both on and off, whatever the build type
  add_executable(test_core tests/core/test_check_active.cpp tests/core/test_check_inactive.cpp)
  target_include_directories(test_core PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(test_core PRIVATE GTest::gtest_main)
  gtest_discover_tests(test_core DISCOVERY_TIMEOUT 60)

  add_executable(test_anim
    tests/anim/test_channel.cpp
    tests/anim/test_channel_properties.cpp
    tests/anim/test_quaternion_channel.cpp
  )
  target_link_libraries(test_anim PRIVATE keyray_anim GTest::gtest_main)
  gtest_discover_tests(test_anim DISCOVERY_TIMEOUT 60)

  add_executable(test_scene
    tests/scene/test_loader.cpp
    tests/scene/test_loader_errors.cpp
    tests/scene/test_snapshot.cpp
    tests/scene/test_mesh_files.cpp
    tests/scene/test_camera_rigs.cpp
    tests/scene/test_gltf.cpp
  )
  target_link_libraries(test_scene PRIVATE keyray GTest::gtest_main)
  target_compile_definitions(test_scene PRIVATE KEYRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_scene DISCOVERY_TIMEOUT 60)

  add_executable(test_render tests/render/test_furnace.cpp tests/render/test_render_command.cpp)
  target_link_libraries(test_render PRIVATE keyray GTest::gtest_main)
  target_compile_definitions(test_render PRIVATE KEYRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}" KEYRAY_BINARY="$<TARGET_FILE:keyray_cli>")
  gtest_discover_tests(test_render DISCOVERY_TIMEOUT 60)

  # Golden images: one test per case folder, rendered and compared by keyray itself
  foreach(case materials lights interpolations hierarchy exr orbit path)
    add_test(NAME golden.${case}
             COMMAND bash ${PROJECT_SOURCE_DIR}/tests/render/golden.sh $<TARGET_FILE:keyray_cli> ${case} ${PROJECT_BINARY_DIR}/golden)
  endforeach()

  add_executable(test_io tests/io/test_compare.cpp)
  target_link_libraries(test_io PRIVATE keyray GTest::gtest_main)
  gtest_discover_tests(test_io DISCOVERY_TIMEOUT 60)

  add_executable(test_cli tests/cli/test_cli.cpp tests/cli/test_scene_commands.cpp tests/cli/test_video.cpp)
  target_link_libraries(test_cli PRIVATE keyray GTest::gtest_main)
  target_compile_definitions(test_cli PRIVATE KEYRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60)
endif()

if(KEYRAY_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
  add_executable(bench_spline bench/bench_spline.cpp)
  target_link_libraries(bench_spline PRIVATE keyray_anim benchmark::benchmark)
  add_executable(bench_rays bench/bench_rays.cpp)
  target_link_libraries(bench_rays PRIVATE keyray)
  add_executable(bench_update bench/bench_update.cpp)
  target_link_libraries(bench_update PRIVATE keyray)
endif()
