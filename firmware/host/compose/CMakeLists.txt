# From a read script to a runnable plan: speech resolved into segments and
# audio, auto signals, the generators' front-end, the rehearsal through the
# engine, sessions (load, play), the cue encoder and loader.
add_library(mien_compose STATIC
  src/speech_plan.cpp src/speech_sources.cpp src/speech_segments.cpp src/speech_audio.cpp src/auto_signals.cpp src/generate.cpp src/rehearsal.cpp
  src/session.cpp src/cue_script.cpp src/cue_encoder.cpp)
target_include_directories(mien_compose PUBLIC include)
target_link_libraries(mien_compose PUBLIC mien_script mien_speech mien_cue mien_firmware
                                   PRIVATE mien_warnings mien_hal_file)
