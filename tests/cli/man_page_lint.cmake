# cli.man_page: the built keyray.1 formats with groff's man macros without a single warning.
#   cmake -DGROFF=path/to/groff -DPAGE=path/to/keyray.1 -P man_page_lint.cmake
execute_process(COMMAND "${GROFF}" -man -ww -z -Tutf8 "${PAGE}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE output ERROR_VARIABLE warnings)
if(NOT rc EQUAL 0 OR NOT warnings STREQUAL "")
  message(FATAL_ERROR "groff on ${PAGE}: exit ${rc}\n${warnings}")
endif()
