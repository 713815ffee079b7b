# An outside project built against an installed keyray, by the package tests (tests/package/).
#   spline_value   links keyray::anim alone, found with COMPONENTS anim: GLM is all it may need
#   cli_version    (CONSUMER_WHOLE_PACKAGE=ON) links keyray::cli, so every layer and dependency
cmake_minimum_required(VERSION 3.20)
project(keyray_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

set(KEYRAY_REQUESTED_VERSION "" CACHE STRING "Version to ask find_package for")
option(CONSUMER_WHOLE_PACKAGE "Find every component and also build cli_version" OFF)

if(CONSUMER_WHOLE_PACKAGE)
  find_package(keyray ${KEYRAY_REQUESTED_VERSION} CONFIG REQUIRED)
else()
  # Prove the spline module needs GLM alone: the package must not even look for the others
  foreach(other embree TBB yaml-cpp tinyobjloader TinyGLTF CLI11 PkgConfig)
    set(CMAKE_DISABLE_FIND_PACKAGE_${other} ON)
  endforeach()
  find_package(keyray ${KEYRAY_REQUESTED_VERSION} CONFIG REQUIRED COMPONENTS anim)
endif()
message(STATUS "keyray ${keyray_VERSION} from ${keyray_DIR}")

add_executable(spline_value main.cpp)
target_link_libraries(spline_value PRIVATE keyray::anim)

if(CONSUMER_WHOLE_PACKAGE)
  add_executable(cli_version cli_version.cpp)
  target_link_libraries(cli_version PRIVATE keyray::cli)
endif()
