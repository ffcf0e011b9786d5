# mien_speech: the hosted speech front-end (espeak-ng synthesis, IPA/mnemonic/
# ARPAbet -> visemes, phones="..." strings, Praat TextGrid import, WAV I/O).
# Hosted only: libespeak-ng is a dependency of this library, never of the engine.

# libespeak-ng (Debian: libespeak-ng-dev; multiarch, so the same lookup works
# natively and for the aarch64 cross build with libespeak-ng-dev:arm64).
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(ESPEAK_NG QUIET espeak-ng)
endif()
find_path(MIEN_ESPEAK_NG_INCLUDE_DIR espeak-ng/speak_lib.h HINTS ${ESPEAK_NG_INCLUDE_DIRS})
find_library(MIEN_ESPEAK_NG_LIBRARY NAMES espeak-ng HINTS ${ESPEAK_NG_LIBRARY_DIRS})
if(NOT MIEN_ESPEAK_NG_LIBRARY AND CMAKE_LIBRARY_ARCHITECTURE)
  # A cross toolchain whose CMAKE_FIND_ROOT_PATH hides the multiarch
  # directories: look in /usr/lib/<triplet> explicitly.
  find_library(MIEN_ESPEAK_NG_LIBRARY NAMES espeak-ng
               PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
endif()
if(NOT MIEN_ESPEAK_NG_INCLUDE_DIR OR NOT MIEN_ESPEAK_NG_LIBRARY)
  message(FATAL_ERROR "mien_speech needs libespeak-ng (headers espeak-ng/speak_lib.h and the library): "
                      "install the Debian package libespeak-ng-dev (for arm64: libespeak-ng-dev:arm64)")
endif()

# nlohmann-json (Debian nlohmann-json3-dev, header only, Multi-Arch: foreign):
# the Rhubarb reader's JSON (json_reader.hpp), included by json_reader.cpp only.
find_package(nlohmann_json 3 CONFIG QUIET)
if(NOT nlohmann_json_FOUND)
  message(FATAL_ERROR "mien_speech needs nlohmann-json 3 (its CMake config): install the Debian package nlohmann-json3-dev")
endif()

add_library(mien_speech STATIC
  src/espeak.cpp
  src/espeak_events.cpp
  src/espeak_words.cpp
  src/ipa.cpp
  src/json_reader.cpp
  src/phones.cpp
  src/rhubarb.cpp
  src/segment.cpp
  src/textgrid.cpp
  src/textgrid_tokens.cpp
  src/utf8.cpp
  src/viseme.cpp
  src/wav.cpp
)
add_library(mien::speech ALIAS mien_speech)
target_include_directories(mien_speech PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# espeak-ng is only used inside the sources; consumers just need to link it.
target_include_directories(mien_speech SYSTEM PRIVATE ${MIEN_ESPEAK_NG_INCLUDE_DIR})
# The viseme set is the engine's (speech depends on the engine, never the
# other way round); the ASCII text helpers are firmware's (mien/text.hpp).
target_link_libraries(mien_speech PUBLIC mien_engine mien_base PRIVATE mien_hal_file nlohmann_json::nlohmann_json ${MIEN_ESPEAK_NG_LIBRARY})
target_compile_features(mien_speech PUBLIC cxx_std_20)
target_link_libraries(mien_speech PRIVATE mien_warnings)
