# mien export (issue 11): the ARKit mapping and the writers (GoogleTest), and
# the CLI end to end (python: Live Link CSV, glTF structure, bad input).
mien_add_test(mien_export_tests PREFIX "export." SOURCES export_test.cpp LIBS mien_frontend mien_export
              INCLUDES ../engine DEFINITIONS MIEN_EXPORT_DOC="${CMAKE_SOURCE_DIR}/docs/export.md")

add_test(NAME export.cli
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_export_cli.py
                 --mien $<TARGET_FILE:mien> --data ${CMAKE_SOURCE_DIR}/tests/speech/data
                 --emulator "${MIEN_EMULATOR}")
