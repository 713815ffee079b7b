# Writes the man page keyray.1: what `keyray help --man` prints, the --help texts as roff. The build
# runs it after linking keyray:
#   cmake -DKEYRAY=path/to/keyray -DOUTPUT=path/to/keyray.1 -P keyray_man_page.cmake
execute_process(COMMAND "${KEYRAY}" help --man RESULT_VARIABLE rc OUTPUT_VARIABLE page ERROR_VARIABLE errors)
if(NOT rc EQUAL 0 OR page STREQUAL "")
  message(FATAL_ERROR "${KEYRAY} help --man failed (exit ${rc}):\n${errors}")
endif()
# Written beside and renamed, so a failed run never leaves half a page that looks up to date
file(WRITE "${OUTPUT}.part" "${page}")
file(RENAME "${OUTPUT}.part" "${OUTPUT}")
