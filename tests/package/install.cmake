# package.install: installs the build tree into a fresh prefix with `cmake --install`, as a user would,
# and checks what arrived: the program runs, every public header is there, the libraries and the CMake
# package are there, and no installed file names the source or build folder (so the prefix can be
# anywhere). The package.find_package tests then build outside projects against that prefix.
#
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DPREFIX=... -DCONFIG=... -DVERSION=...
#         -DBINDIR=... -DLIBDIR=... -DINCLUDEDIR=... -DCMAKEDIR=... -DMANPAGE=... -P install.cmake
# The *DIR values are relative to the prefix; MANPAGE is the man page's (empty when none is built).
cmake_minimum_required(VERSION 3.20)

foreach(var BUILD_DIR SOURCE_DIR PREFIX VERSION BINDIR LIBDIR INCLUDEDIR CMAKEDIR)
  if("${${var}}" STREQUAL "")
    message(FATAL_ERROR "install.cmake needs -D${var}=...")
  endif()
endforeach()

file(REMOVE_RECURSE "${PREFIX}")
set(config_args "")
if(CONFIG)
  set(config_args --config "${CONFIG}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}" ${config_args}
                RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc}):\n${log}")
endif()

set(problems "")
macro(expect_file relative)
  if(NOT EXISTS "${PREFIX}/${relative}")
    string(APPEND problems "  missing: ${relative}\n")
  endif()
endmacro()

# The program, and that it is the one just built
expect_file("${BINDIR}/keyray")
execute_process(COMMAND "${PREFIX}/${BINDIR}/keyray" --version RESULT_VARIABLE rc OUTPUT_VARIABLE printed)
if(NOT rc EQUAL 0 OR NOT printed STREQUAL "keyray ${VERSION}\n")
  string(APPEND problems "  ${BINDIR}/keyray --version: exit ${rc}, printed '${printed}', expected 'keyray ${VERSION}'\n")
endif()

# Every public header, and the generated version header
file(GLOB_RECURSE headers RELATIVE "${SOURCE_DIR}/include" "${SOURCE_DIR}/include/keyray/*.hpp")
foreach(header IN LISTS headers)
  expect_file("${INCLUDEDIR}/${header}")
endforeach()
expect_file("${INCLUDEDIR}/keyray/core/version.hpp")

# The libraries and the package
foreach(layer core anim scene render io cli)
  file(GLOB library "${PREFIX}/${LIBDIR}/*keyray_${layer}.*")
  if(NOT library)
    string(APPEND problems "  missing: the keyray_${layer} library in ${LIBDIR}/\n")
  endif()
endforeach()
foreach(file keyrayConfig.cmake keyrayConfigVersion.cmake keyrayTargets.cmake)
  expect_file("${CMAKEDIR}/${file}")
endforeach()
if(MANPAGE)
  expect_file("${MANPAGE}")
endif()

# Nothing installed may point back into the source or build folder
file(GLOB_RECURSE texts "${PREFIX}/${CMAKEDIR}/*" "${PREFIX}/${INCLUDEDIR}/keyray/*")
if(MANPAGE)
  list(APPEND texts "${PREFIX}/${MANPAGE}")
endif()
foreach(text IN LISTS texts)
  if(EXISTS "${text}")
    file(READ "${text}" content)
    foreach(folder "${SOURCE_DIR}" "${BUILD_DIR}")
      string(FIND "${content}" "${folder}" at)
      if(NOT at EQUAL -1)
        file(RELATIVE_PATH name "${PREFIX}" "${text}")
        string(APPEND problems "  ${name} names ${folder}\n")
      endif()
    endforeach()
  endif()
endforeach()

if(problems)
  message(FATAL_ERROR "install into ${PREFIX}:\n${problems}")
endif()
message(STATUS "installed into ${PREFIX}")
