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
# -DKEYRAY_FUZZ=ON (Clang): the libFuzzer targets of fuzz/, every library instrumented
include(cmake/Fuzzing.cmake)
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
# Debian 12's libassimp-dev 5.2.5: config in lib/cmake/assimp-5.2, target assimp::assimp (the library reports
# itself as 5.2.4); it pulls in draco, minizip, zlib and a static librt through its own config. Trap: Debian's
# libdraco.so exports its own build of tinygltf (117 tinygltf:: symbols, another layout): wherever draco comes
# before libtinygltf.so on a link line, tinygltf's calls bind to draco's copy and glTF loading corrupts memory.
# So TinyGLTF::TinyGLTF is always named before assimp::assimp.
find_package(assimp CONFIG REQUIRED)
# Debian's OpenImageIO CMake target names OpenCV's include folder; the pkg-config target does not
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

# --- The spline module: its own library, GLM and the standard library only ---
add_library(keyray_anim STATIC
  src/anim/channel.cpp
  src/anim/quaternion_channel.cpp
  src/anim/interpolation.cpp
  src/anim/key_rules.cpp
)
target_include_directories(keyray_anim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(keyray_anim PUBLIC glm::glm)

# --- One library per layer; the link dependencies are the layering (anim <- scene <- render; io uses
# core only; cli on top), so an include the wrong way fails to link ---
add_library(keyray_core STATIC
  src/core/text.cpp
  src/core/signals.cpp
  src/core/paths.cpp
  src/core/limits.cpp
  src/core/view_transform.cpp
)
target_include_directories(keyray_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(keyray_core PUBLIC glm::glm)

add_library(keyray_scene STATIC
  src/scene/yaml_document.cpp
  src/scene/yaml_reader.cpp
  src/scene/channel_reader.cpp
  src/scene/loader.cpp
  src/scene/arrays.cpp
  src/scene/snapshot.cpp
  src/scene/channels.cpp
  src/scene/mesh_files.cpp
  src/scene/camera_rigs.cpp
  src/scene/camera_clearance.cpp
  src/scene/degenerate.cpp
  src/scene/turntable.cpp
  src/scene/gltf_import.cpp
  src/scene/assimp_import.cpp
  src/scene/deform.cpp
  src/scene/clips.cpp
  src/scene/reference.cpp
  src/scene/textures.cpp
)
target_link_libraries(keyray_scene PUBLIC keyray_anim keyray_core PRIVATE yaml-cpp tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF assimp::assimp)

add_library(keyray_render STATIC
  src/render/shapes.cpp
  src/render/render_scene.cpp
  src/render/bsdf.cpp
  src/render/lights.cpp
  src/render/light_tree.cpp
  src/render/integrator.cpp
  src/render/film.cpp
  src/render/renderer.cpp
  src/render/adaptive.cpp
  src/render/texturing.cpp
  src/render/denoise.cpp
)
# render reads images (environment maps, textures) through io, the one layer that knows OpenImageIO
target_link_libraries(keyray_render PUBLIC keyray_scene keyray_io embree TBB::tbb)

add_library(keyray_io STATIC
  src/io/image_file.cpp
  src/io/atomic_file.cpp
  src/io/plot.cpp
  src/io/sequence.cpp
  src/io/compare.cpp
  src/io/flip.cpp
  src/io/video.cpp
  src/io/texture.cpp
)
target_link_libraries(keyray_io PUBLIC keyray_core PkgConfig::OIIO)

add_library(keyray_cli STATIC
  src/cli/app.cpp
  src/cli/spline_demo.cpp
  src/cli/scene_commands.cpp
  src/cli/render_command.cpp
  src/cli/chunks.cpp
  src/cli/progress.cpp
  src/cli/provenance.cpp
  src/cli/compare_command.cpp
  src/cli/video_commands.cpp
  src/cli/denoise_command.cpp
  src/cli/help_command.cpp
)
target_link_libraries(keyray_cli PUBLIC keyray_render keyray_io CLI11::CLI11)

# --- The thin executable, at build/keyray ---
add_executable(keyray src/main.cpp)
set_target_properties(keyray PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(keyray PRIVATE keyray_cli)

# --- Prints the generated kind reference for scripts/update-docs.sh; a build tool, not installed ---
add_executable(keyray_reference tools/keyray_reference.cpp)
set_target_properties(keyray_reference PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(keyray_reference PRIVATE keyray_scene)
add_executable(keyray_obj_load tools/keyray_obj_load.cpp)
set_target_properties(keyray_obj_load PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(keyray_obj_load PRIVATE keyray_scene)

if(KEYRAY_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  include(GoogleTest)
  # KEYRAY_DCHECK, both on and off, whatever the build type
  add_executable(test_core tests/core/test_check_active.cpp tests/core/test_check_inactive.cpp tests/core/test_distribution.cpp
    tests/core/test_paths.cpp tests/core/test_view_transform.cpp)
  target_include_directories(test_core PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(test_core PRIVATE keyray_core GTest::gtest_main glm::glm)
  gtest_discover_tests(test_core DISCOVERY_TIMEOUT 60)

  add_executable(test_anim
    tests/anim/test_channel.cpp
    tests/anim/test_channel_properties.cpp
    tests/anim/test_quaternion_channel.cpp
    tests/anim/test_key_rules.cpp
  )
  target_link_libraries(test_anim PRIVATE keyray_anim GTest::gtest_main)
  gtest_discover_tests(test_anim DISCOVERY_TIMEOUT 60)

  add_executable(test_scene
    tests/scene/test_loader.cpp
    tests/scene/test_loader_errors.cpp
    tests/scene/test_snapshot.cpp
    tests/scene/test_mesh_files.cpp
    tests/scene/test_mesh_smoothing.cpp
    tests/scene/test_camera_rigs.cpp
    tests/scene/test_gltf.cpp
    tests/scene/test_assimp.cpp
    tests/scene/test_gltf_deform.cpp
    tests/scene/test_clips.cpp
    tests/scene/test_gltf_strict.cpp
    tests/scene/test_gltf_lights_cameras.cpp
    tests/scene/test_material_mapping.cpp
    tests/scene/test_reference.cpp
    tests/scene/test_textures.cpp
    tests/scene/test_environment_loader.cpp
  )
  # The tests write FBX files with Assimp's exporter (tinygltf before assimp: see find_package(assimp))
  target_link_libraries(test_scene PRIVATE keyray_scene TinyGLTF::TinyGLTF assimp::assimp GTest::gtest_main)
  target_compile_definitions(test_scene PRIVATE KEYRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_scene DISCOVERY_TIMEOUT 60)
  # A generated 1 M triangle OBJ loads, with progress lines when KEYRAY_PROGRESS=1 and none otherwise
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME scene.large_obj
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/scene/large_obj_test.py $<TARGET_FILE:keyray>
                     ${PROJECT_BINARY_DIR}/large_obj)
    set_tests_properties(scene.large_obj PROPERTIES TIMEOUT 120)
  endif()

  add_executable(test_render tests/render/test_furnace.cpp tests/render/test_render_command.cpp tests/render/test_sampling.cpp tests/render/test_sampler.cpp
    tests/render/test_pbr.cpp
    tests/render/test_outputs.cpp tests/render/test_texturing.cpp tests/render/test_environment.cpp tests/render/test_numeric.cpp
    tests/render/test_denoise.cpp
    tests/render/test_motion.cpp
    tests/render/test_deform.cpp
    tests/render/test_gltf_lights.cpp
    tests/render/test_light_tree.cpp)
  target_link_libraries(test_render PRIVATE keyray_cli GTest::gtest_main)
  target_compile_definitions(test_render PRIVATE KEYRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}" KEYRAY_BINARY="$<TARGET_FILE:keyray>")
  gtest_discover_tests(test_render DISCOVERY_TIMEOUT 60)

  # Golden images: one test per case folder, rendered and compared by keyray itself
  foreach(case materials lights interpolations hierarchy exr orbit path pbr uv_orientation envmap sky sun_angle obj_materials pbr_textured
      motion_transform motion_camera dof motion_deform skinned morph)
    add_test(NAME golden.${case}
             COMMAND bash ${PROJECT_SOURCE_DIR}/tests/render/golden.sh $<TARGET_FILE:keyray> ${case} ${PROJECT_BINARY_DIR}/golden)
  endforeach()

  # The corpus of bad inputs (tests/bad/): each case's exact message and exit code, within a time limit
  add_test(NAME bad.corpus
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bad/run.sh $<TARGET_FILE:keyray> ${PROJECT_SOURCE_DIR}/tests/bad ${PROJECT_BINARY_DIR}/bad)
  set_tests_properties(bad.corpus PROPERTIES TIMEOUT 600)

  # Blender Cycles light units against keyray's (docs/rendering.md, "Light units for Blender users"):
  # a lit plane rendered by both; skipped (77) without blender on PATH
  add_test(NAME render.blender_units
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/render/blender_units.sh $<TARGET_FILE:keyray> ${PROJECT_BINARY_DIR}/blender-units)
  set_tests_properties(render.blender_units PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

  # The map environment's orientation against Cycles' (docs/rendering.md, "Environment maps"); skipped
  # (77) without blender on PATH
  add_test(NAME render.blender_envmap
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/render/blender_envmap.sh $<TARGET_FILE:keyray>
                   ${PROJECT_SOURCE_DIR}/scenes/hdri/sunset.exr ${PROJECT_BINARY_DIR}/blender-envmap)
  set_tests_properties(render.blender_envmap PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

  # Every frame of every example scene: rendered tiny, each read back and refused when black, one
  # colour or NaN
  add_test(NAME render.every_frame
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/render/every_frame.sh $<TARGET_FILE:keyray> ${PROJECT_SOURCE_DIR}/scenes ${PROJECT_BINARY_DIR}/every-frame)
  set_tests_properties(render.every_frame PROPERTIES TIMEOUT 120)

  add_executable(test_io tests/io/test_compare.cpp tests/io/test_atomic_file.cpp tests/io/test_flip.cpp tests/io/test_texture.cpp)
  target_link_libraries(test_io PRIVATE keyray_io keyray_cli GTest::gtest_main)
  target_compile_definitions(test_io PRIVATE KEYRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_io DISCOVERY_TIMEOUT 60)

  add_executable(test_cli tests/cli/test_cli.cpp tests/cli/test_help.cpp tests/cli/test_scene_commands.cpp tests/cli/test_video.cpp
    tests/cli/test_turntable.cpp tests/cli/test_output_commands.cpp tests/cli/test_camera_commands.cpp)
  target_link_libraries(test_cli PRIVATE keyray_cli TinyGLTF::TinyGLTF assimp::assimp GTest::gtest_main)  # Assimp's exporter writes test models
  target_compile_definitions(test_cli PRIVATE KEYRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60)

  # Farm tasks: chunks, --check, progress and logs, signals, kills and concurrent tasks (docs/farm.md)
  add_executable(test_farm tests/farm/test_farm.cpp tests/farm/test_deploy.cpp)
  target_link_libraries(test_farm PRIVATE keyray_cli yaml-cpp GTest::gtest_main)
  target_compile_definitions(test_farm PRIVATE KEYRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}" KEYRAY_BINARY="$<TARGET_FILE:keyray>")
  gtest_discover_tests(test_farm DISCOVERY_TIMEOUT 60)
endif()

if(KEYRAY_FUZZ)
  add_subdirectory(fuzz)
endif()

if(KEYRAY_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
  add_executable(bench_spline bench/bench_spline.cpp)
  target_link_libraries(bench_spline PRIVATE keyray_anim benchmark::benchmark)
  add_executable(bench_rays bench/bench_rays.cpp)
  target_link_libraries(bench_rays PRIVATE keyray_render)
  add_executable(bench_update bench/bench_update.cpp)
  target_link_libraries(bench_update PRIVATE keyray_render)
  add_executable(bench_light_tree bench/bench_light_tree.cpp)
  target_link_libraries(bench_light_tree PRIVATE keyray_render)
endif()

# =====================================================================================================
# Installation and the CMake package (keep this block last; see README "Installing").
# cmake --install build --prefix P installs bin/keyray, include/keyray/ (the whole tree, plus the
# generated version.hpp), the static libraries, and lib/cmake/keyray/ for find_package(keyray CONFIG),
# whose targets are keyray::core, ::anim, ::scene, ::render, ::io, ::cli and ::keyray (the program).
# =====================================================================================================
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The version header: generated, so the installed package carries the version too
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/keyray/core/version.hpp @ONLY)
target_include_directories(keyray_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)

# The package's target names, usable in this build tree too (keyray::anim is keyray_anim). A new
# layer library goes in this list and in cmake/keyrayConfig.cmake.in's table
set(KEYRAY_LAYERS core anim scene render io cli)
list(TRANSFORM KEYRAY_LAYERS PREPEND keyray_ OUTPUT_VARIABLE KEYRAY_LIBRARIES)
foreach(layer IN LISTS KEYRAY_LAYERS)
  add_library(keyray::${layer} ALIAS keyray_${layer})
  set_target_properties(keyray_${layer} PROPERTIES EXPORT_NAME ${layer})
endforeach()
add_executable(keyray::keyray ALIAS keyray)

set(KEYRAY_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/keyray CACHE STRING
    "Where the CMake package files are installed, relative to the prefix")

install(TARGETS keyray EXPORT keyrayTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${KEYRAY_LIBRARIES}
  EXPORT keyrayTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/keyray DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h" PATTERN "*.inl")
install(FILES ${PROJECT_BINARY_DIR}/include/keyray/core/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/keyray/core)

# The static libraries' private dependencies are in the export as $<LINK_ONLY:...>: the package config
# looks them up (per component) and recreates PkgConfig::OIIO, see cmake/keyrayConfig.cmake.in
install(EXPORT keyrayTargets NAMESPACE keyray:: FILE keyrayTargets.cmake DESTINATION ${KEYRAY_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/keyrayConfig.cmake.in ${PROJECT_BINARY_DIR}/keyrayConfig.cmake
  INSTALL_DESTINATION ${KEYRAY_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/keyrayConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/keyrayConfig.cmake ${PROJECT_BINARY_DIR}/keyrayConfigVersion.cmake
  DESTINATION ${KEYRAY_INSTALL_CMAKEDIR})

# The man page keyray.1, made by the keyray just built from its --help texts (keyray help --man)
if(CMAKE_CROSSCOMPILING)
  set(KEYRAY_MAN_PAGE_DEFAULT OFF)
else()
  set(KEYRAY_MAN_PAGE_DEFAULT ON)
endif()
option(KEYRAY_BUILD_MAN_PAGE "Generate and install keyray.1 (runs the built keyray)" ${KEYRAY_MAN_PAGE_DEFAULT})
set(KEYRAY_INSTALLED_MAN_PAGE "")
if(KEYRAY_BUILD_MAN_PAGE)
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/keyray.1
    COMMAND ${CMAKE_COMMAND} -DKEYRAY=$<TARGET_FILE:keyray> -DOUTPUT=${PROJECT_BINARY_DIR}/keyray.1
            -P ${PROJECT_SOURCE_DIR}/cmake/keyray_man_page.cmake
    DEPENDS keyray ${PROJECT_SOURCE_DIR}/cmake/keyray_man_page.cmake
    COMMENT "Generating keyray.1 with keyray help --man"
    VERBATIM)
  add_custom_target(keyray_man_page ALL DEPENDS ${PROJECT_BINARY_DIR}/keyray.1)
  install(FILES ${PROJECT_BINARY_DIR}/keyray.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  set(KEYRAY_INSTALLED_MAN_PAGE ${CMAKE_INSTALL_MANDIR}/man1/keyray.1)

  find_program(KEYRAY_GROFF groff)
  if(KEYRAY_BUILD_TESTS AND KEYRAY_GROFF)
    add_test(NAME cli.man_page
             COMMAND ${CMAKE_COMMAND} -DGROFF=${KEYRAY_GROFF} -DPAGE=${PROJECT_BINARY_DIR}/keyray.1
                     -P ${PROJECT_SOURCE_DIR}/tests/cli/man_page_lint.cmake)
  endif()
endif()

# package.install fills a fresh prefix with cmake --install; package.find_package builds an outside
# project (tests/package/consumer/) linking keyray::anim alone, package.find_package_all one linking
# keyray::cli. Paths come from this build's configure, so the tests run wherever the clone is.
set(KEYRAY_INSTALL_DIRS ${CMAKE_INSTALL_BINDIR} ${CMAKE_INSTALL_LIBDIR} ${CMAKE_INSTALL_INCLUDEDIR} ${KEYRAY_INSTALL_CMAKEDIR}
    ${CMAKE_INSTALL_MANDIR})
set(KEYRAY_INSTALL_DIRS_RELATIVE ON)
foreach(dir IN LISTS KEYRAY_INSTALL_DIRS)
  if(IS_ABSOLUTE "${dir}")
    set(KEYRAY_INSTALL_DIRS_RELATIVE OFF)
  endif()
endforeach()
if(KEYRAY_BUILD_TESTS AND NOT KEYRAY_INSTALL_DIRS_RELATIVE)
  message(STATUS "An install folder is absolute: no package tests (they install into a temporary prefix)")
elseif(KEYRAY_BUILD_TESTS)
  set(package_test_dir ${PROJECT_BINARY_DIR}/package-test)
  add_test(NAME package.install
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DPREFIX=${package_test_dir}/prefix -DCONFIG=$<CONFIG> -DVERSION=${PROJECT_VERSION}
                   -DBINDIR=${CMAKE_INSTALL_BINDIR} -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                   -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR} -DCMAKEDIR=${KEYRAY_INSTALL_CMAKEDIR}
                   -DMANPAGE=${KEYRAY_INSTALLED_MAN_PAGE}
                   -P ${PROJECT_SOURCE_DIR}/tests/package/install.cmake)
  set_tests_properties(package.install PROPERTIES FIXTURES_SETUP keyray_package TIMEOUT 120)

  set(package_consumer_args
      -DPREFIX=${package_test_dir}/prefix -DCMAKEDIR=${KEYRAY_INSTALL_CMAKEDIR}
      -DSOURCE=${PROJECT_SOURCE_DIR}/tests/package/consumer -DGENERATOR=${CMAKE_GENERATOR}
      -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
      "-DCXX_FLAGS=${CMAKE_CXX_FLAGS} ${KEYRAY_SANITIZER_FLAGS}" "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS} ${KEYRAY_SANITIZER_FLAGS}"
      -DCONFIG=$<CONFIG> -DVERSION=${PROJECT_VERSION})
  add_test(NAME package.find_package
           COMMAND ${CMAKE_COMMAND} ${package_consumer_args} -DBINARY=${package_test_dir}/anim -DWHOLE=OFF
                   -DPROGRAM=spline_value "-DEXPECTED=linear 0:1 4:9 at 1: value 3 derivative 2"
                   -P ${PROJECT_SOURCE_DIR}/tests/package/consumer.cmake)
  add_test(NAME package.find_package_all
           COMMAND ${CMAKE_COMMAND} ${package_consumer_args} -DBINARY=${package_test_dir}/all -DWHOLE=ON
                   -DPROGRAM=cli_version
                   "-DEXPECTED=run: keyray ${PROJECT_VERSION} (exit 0); header: ${PROJECT_VERSION}"
                   -P ${PROJECT_SOURCE_DIR}/tests/package/consumer.cmake)
  set_tests_properties(package.find_package package.find_package_all PROPERTIES
                       FIXTURES_REQUIRED keyray_package TIMEOUT 120)
endif()
