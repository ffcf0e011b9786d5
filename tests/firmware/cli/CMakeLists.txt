# The `mien` command end to end, one python script per area, each a ctest
# named cli.<area> (tests/support/mien_cli.py is their scaffolding).
# contract and cue run in every hosted preset (determinism checks); the rest
# with the full tests.
function(mien_add_cli_test area)
  add_test(NAME cli.${area}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_${area}.py
                   --mien $<TARGET_FILE:mien> --emulator "${MIEN_EMULATOR}" ${ARGN})
endfunction()

mien_add_cli_test(contract --examples ${CMAKE_SOURCE_DIR}/examples)
mien_add_cli_test(cue --examples ${CMAKE_SOURCE_DIR}/examples)
if(NOT MIEN_FULL_TESTS)
  return()
endif()
mien_add_cli_test(hardware --boards ${CMAKE_SOURCE_DIR}/boards --examples ${CMAKE_SOURCE_DIR}/examples)
mien_add_cli_test(export --data ${CMAKE_SOURCE_DIR}/tests/firmware/host/speech/data)
mien_add_cli_test(sim)
mien_add_cli_test(markup_docs --doc ${CMAKE_SOURCE_DIR}/docs/markup.md)
if(TARGET mien_live)
  mien_add_cli_test(serve --doc ${CMAKE_SOURCE_DIR}/docs/live.md)
endif()
