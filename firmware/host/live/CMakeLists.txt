# The live session (mien serve): the request protocol (NDJSON, nlohmann-json),
# the session that turns requests into the live plan source's items, and the
# runners (live on the paced loop, replay of a recorded session).
find_package(nlohmann_json 3 CONFIG QUIET)  # nlohmann-json3-dev
if(NOT nlohmann_json_FOUND)
  message(STATUS "mien: nlohmann-json not found: no live session (mien serve) in this build")
  return()
endif()
find_package(Threads REQUIRED)
# TCP and WebSocket clients (--listen): Boost.Asio and Boost.Beast, header
# only (libboost-dev).
find_package(Boost 1.74 QUIET)
if(NOT Boost_FOUND)
  message(STATUS "mien: Boost (libboost-dev) not found: no live session (mien serve) in this build")
  return()
endif()
add_library(mien_live STATIC src/protocol.cpp src/session.cpp src/session_compose.cpp src/session_clauses.cpp src/session_commit.cpp src/idle_life.cpp
                      src/serve.cpp src/serve_replay.cpp src/frame_stream.cpp src/net.cpp src/marks.cpp src/session_marks.cpp
                      src/session_interrupt.cpp src/placement.cpp src/board_output.cpp src/speech_audio.cpp src/realtime.cpp)
target_include_directories(mien_live PUBLIC include)
target_link_libraries(mien_live PUBLIC mien_compose mien_firmware mien_export nlohmann_json::nlohmann_json mien_hal_file mien_hal_host
                                       Boost::boost
                                       Threads::Threads
                                PRIVATE mien_warnings)
# mien's own audio output for say (speech_audio.hpp): SDL2's audio, as
# `mien play`; a cross build without the target's SDL2 serves without sound.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MIEN_LIVE_SDL2 QUIET IMPORTED_TARGET sdl2)
if(MIEN_LIVE_SDL2_FOUND)
  target_sources(mien_live PRIVATE src/speech_audio_sdl.cpp)
  target_link_libraries(mien_live PRIVATE PkgConfig::MIEN_LIVE_SDL2)
else()
  target_sources(mien_live PRIVATE src/speech_audio_none.cpp)
endif()
