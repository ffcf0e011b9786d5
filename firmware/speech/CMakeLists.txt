# mien_speech: the hosted speech front-end (phoneme -> viseme mappings,
# phones="..." strings, Praat TextGrid import, WAV I/O; espeak-ng synthesis
# joins later).

add_library(mien_speech STATIC
  src/ipa.cpp
  src/phones.cpp
  src/segment.cpp
  src/textgrid.cpp
  src/utf8.cpp
  src/viseme.cpp
  src/wav.cpp
)
add_library(mien::speech ALIAS mien_speech)
target_include_directories(mien_speech PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(mien_speech PUBLIC cxx_std_20)
target_compile_options(mien_speech PRIVATE ${MIEN_WARNINGS})
