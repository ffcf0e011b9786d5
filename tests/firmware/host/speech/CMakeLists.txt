# Tests of the hosted speech front-end (mien_speech).
mien_add_test(mien_speech_tests PREFIX "speech."
  SOURCES test_viseme.cpp test_espeak.cpp test_espeak_events.cpp test_phones.cpp test_textgrid.cpp test_rhubarb.cpp test_wav.cpp
  LIBS mien_speech
  DEFINITIONS MIEN_SPEECH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
              MIEN_DEATH_TEST_STYLE="$<IF:$<BOOL:${CMAKE_CROSSCOMPILING}>,fast,threadsafe>"
  PROPERTIES LABELS "speech" TIMEOUT 300)

# Recorded speech (TextGrid, Rhubarb) through the front-end and the engine.
mien_add_test(mien_recorded_speech_tests PREFIX "speech." SOURCES test_recorded_speech.cpp LIBS mien_compose
              INCLUDES ${CMAKE_SOURCE_DIR}/tests/engine DEFINITIONS MIEN_SPEECH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
              PROPERTIES LABELS "speech")
