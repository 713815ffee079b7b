# package.find_package*: configures and builds the outside project in tests/package/consumer/ against
# the prefix package.install filled, runs one of its programs and compares what it prints.
#
#   cmake -DPREFIX=... -DCMAKEDIR=... -DSOURCE=... -DBINARY=... -DGENERATOR=... -DMAKE_PROGRAM=...
#         -DCXX_COMPILER=... -DCXX_FLAGS=... -DLINKER_FLAGS=... -DCONFIG=... -DVERSION=...
#         -DWHOLE=ON|OFF -DPROGRAM=... -DEXPECTED=... -P consumer.cmake
cmake_minimum_required(VERSION 3.20)

foreach(var PREFIX CMAKEDIR SOURCE BINARY GENERATOR CXX_COMPILER VERSION WHOLE PROGRAM EXPECTED)
  if("${${var}}" STREQUAL "")
    message(FATAL_ERROR "consumer.cmake needs -D${var}=...")
  endif()
endforeach()

macro(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${step} failed (${rc}):\n${log}")
  endif()
endmacro()

# Configure with the same tools as keyray's own build, finding keyray in PREFIX only
file(REMOVE_RECURSE "${BINARY}")
set(args -S "${SOURCE}" -B "${BINARY}" -G "${GENERATOR}"
    "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}"
    "-DCMAKE_PREFIX_PATH=${PREFIX}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
    "-DKEYRAY_REQUESTED_VERSION=${VERSION}" "-DCONSUMER_WHOLE_PACKAGE=${WHOLE}")
if(MAKE_PROGRAM)
  list(APPEND args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()
if(CONFIG)
  list(APPEND args "-DCMAKE_BUILD_TYPE=${CONFIG}")
endif()
run("configuring the consumer" "${CMAKE_COMMAND}" ${args})

file(STRINGS "${BINARY}/CMakeCache.txt" found REGEX "^keyray_DIR:")
string(REGEX REPLACE "^keyray_DIR:[A-Z]+=" "" found "${found}")
file(REAL_PATH "${found}" found)
file(REAL_PATH "${PREFIX}/${CMAKEDIR}" wanted)
if(NOT found STREQUAL wanted)
  message(FATAL_ERROR "the consumer found keyray in '${found}', not in '${wanted}'")
endif()

set(config_args "")
if(CONFIG)
  set(config_args --config "${CONFIG}")
endif()
run("building the consumer" "${CMAKE_COMMAND}" --build "${BINARY}" ${config_args})

# bin/ for single-configuration generators, bin/CONFIG/ for the others
set(program "${BINARY}/bin/${PROGRAM}")
if(NOT EXISTS "${program}" AND CONFIG)
  set(program "${BINARY}/bin/${CONFIG}/${PROGRAM}")
endif()
execute_process(COMMAND "${program}" RESULT_VARIABLE rc OUTPUT_VARIABLE printed ERROR_VARIABLE errors)
if(NOT rc EQUAL 0 OR NOT printed STREQUAL "${EXPECTED}\n")
  message(FATAL_ERROR "${PROGRAM}: exit ${rc}\nprinted:  ${printed}expected: ${EXPECTED}\n${errors}")
endif()
message(STATUS "${PROGRAM}: ${printed}")
