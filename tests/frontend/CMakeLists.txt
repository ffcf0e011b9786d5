# The front-end's new tags and signal shapes (gtest), and the examples of
# docs/markup.md run through the CLI.
mien_add_test(mien_signals_tests PREFIX "frontend." SOURCES signals_test.cpp LIBS mien_frontend)

add_test(NAME cli.markup_docs_examples
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_markup_docs.py
                 --mien $<TARGET_FILE:mien> --doc ${CMAKE_SOURCE_DIR}/docs/markup.md --emulator "${MIEN_EMULATOR}")
