# Composing the plan: auto signals, the steps of resolve_speech; the lips over a corpus and the
# corrections (closure, contact, rounding) through speech and the engine.
mien_add_test(mien_compose_tests PREFIX "frontend." SOURCES auto_signals_test.cpp generate_test.cpp narration_test.cpp speech_parts_test.cpp LIBS mien_compose
  INCLUDES ${CMAKE_SOURCE_DIR}/tests/support
  DEFINITIONS MIEN_COMPOSE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data" MIEN_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")

mien_add_test(mien_lipsync_tests PREFIX "lipsync." SOURCES corpus_test.cpp LIBS mien_compose
  INCLUDES ${CMAKE_SOURCE_DIR}/tests/engine
  DEFINITIONS MIEN_LIPSYNC_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/corpus.txt" MIEN_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")

mien_add_test(mien_corrections_tests PREFIX "corrections." SOURCES corrections_test.cpp graded_test.cpp LIBS mien_compose
  INCLUDES ${CMAKE_SOURCE_DIR}/tests/engine
  DEFINITIONS MIEN_LIPSYNC_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data" MIEN_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")
