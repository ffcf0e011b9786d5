# The bad-input corpus (manifest.tsv; docs/reliability.md "Bad input"):
# every file must give exit 2, its diagnostics and nothing else.
add_test(NAME cli.bad_input
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_bad_input.py
                 --mien $<TARGET_FILE:mien> --emulator "${MIEN_EMULATOR}")
set_tests_properties(cli.bad_input PROPERTIES TIMEOUT 300)
mien_test_cost(cli.bad_input 30)
