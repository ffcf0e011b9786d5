# mien export: the ARKit mapping and the writers (the CLI end to end:
# tests/firmware/cli, cli.export).
mien_add_test(mien_export_tests PREFIX "export." SOURCES export_test.cpp LIBS mien_compose mien_export
              INCLUDES ${CMAKE_SOURCE_DIR}/tests/engine DEFINITIONS MIEN_EXPORT_DOC="${CMAKE_SOURCE_DIR}/docs/export.md")
