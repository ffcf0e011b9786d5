# Reading scripts: the markup readers, the emotion rules, the signal shapes
# (the examples of docs/markup.md through the CLI: tests/firmware/cli).
mien_add_test(mien_frontend_tests PREFIX "frontend."
  SOURCES markup_test.cpp emotion_test.cpp signals_test.cpp LIBS mien_compose)
