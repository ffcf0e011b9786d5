# The freestanding engine: no heap, no exceptions, no RTTI, no floats, no OS.
# The cortex-m4 images link it with malloc/new/exception support banned.
add_library(mien_engine STATIC
  src/engine.cpp
  src/engine_admit.cpp
  src/resolve.cpp
  src/speech_cut.cpp
  src/resolve_graded.cpp
  src/graded_head.cpp
  src/late_speech.cpp
  src/fixed.cpp
  src/conflicts.cpp
  src/params.cpp
  src/lips.cpp
  src/visemes.cpp
  src/generators/common.cpp
  src/generators/blinks.cpp
  src/generators/gaze.cpp
  src/generators/head.cpp
  src/generators/generators.cpp
)
target_include_directories(mien_engine PUBLIC include)
# mien_freestanding: no exceptions, RTTI or guarded statics, and code that could
# pull floating point into the engine fails to compile.
target_link_libraries(mien_engine PRIVATE mien_warnings mien_freestanding)
