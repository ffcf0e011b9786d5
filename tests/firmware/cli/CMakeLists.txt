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
set_tests_properties(cli.contract PROPERTIES ENVIRONMENT "MIEN_TEST_SAMPLE=${MIEN_TEST_SAMPLE}")
if(MIEN_TEST_SAMPLE GREATER 1)
  # The whole contract, for the long runs (tests/CMakeLists.txt, MIEN_TEST_SAMPLE).
  add_test(NAME cli.contract.full
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_contract.py
                   --mien $<TARGET_FILE:mien> --emulator "${MIEN_EMULATOR}" --examples ${CMAKE_SOURCE_DIR}/examples)
  set_tests_properties(cli.contract.full PROPERTIES LABELS long ENVIRONMENT "MIEN_TEST_SAMPLE=1")
endif()
mien_add_cli_test(cue --examples ${CMAKE_SOURCE_DIR}/examples)
mien_test_cost(cli.contract 60 cli.cue 50)
if(NOT MIEN_FULL_TESTS)
  return()
endif()
mien_add_cli_test(hardware --boards ${CMAKE_SOURCE_DIR}/boards --examples ${CMAKE_SOURCE_DIR}/examples)
mien_add_cli_test(servo --boards ${CMAKE_SOURCE_DIR}/boards --examples ${CMAKE_SOURCE_DIR}/examples)
mien_add_cli_test(export --data ${CMAKE_SOURCE_DIR}/tests/firmware/host/speech/data)
mien_add_cli_test(sim)
mien_add_cli_test(gltf)
mien_add_cli_test(preview)
mien_add_cli_test(markup_docs --doc ${CMAKE_SOURCE_DIR}/docs/markup.md)
if(TARGET mien_live)
  mien_add_cli_test(serve --doc ${CMAKE_SOURCE_DIR}/docs/live.md)
  mien_add_cli_test(serve_net)
  mien_add_cli_test(serve_sinks --boards ${CMAKE_SOURCE_DIR}/boards)
  mien_add_cli_test(serve_replay)
  mien_add_cli_test(serve_realtime)
  # say's audio plays to SDL's dummy driver (no sound device in CI); serve_sinks picks its own.
  set_tests_properties(cli.serve cli.serve_net PROPERTIES ENVIRONMENT "SDL_AUDIODRIVER=dummy")
endif()
mien_test_cost(cli.hardware 38 cli.servo 29 cli.export 22 cli.sim 30 cli.preview 45 cli.markup_docs 8)
if(TARGET mien_live)
  mien_test_cost(cli.serve 30 cli.serve_net 35 cli.serve_replay 3 cli.serve_realtime 2)
endif()
