# The application: tick loop (all boards), hosted front-end and the CLI.
add_subdirectory(loop)  # the tick loop: every board
add_subdirectory(cue)   # the compiled cue format: decoder on every board, encoder hosted
add_subdirectory(target/hid_device)  # the device side of HID v1: every board
add_library(mien_firmware INTERFACE)
target_include_directories(mien_firmware INTERFACE include)
target_link_libraries(mien_firmware INTERFACE mien_engine mien_hal mien_firmware_loop)

if(MIEN_BAREMETAL)
  add_subdirectory(player)  # the bare-metal cue player (mien_add_cue_image)
  return()  # the rest is the hosted front-end and CLI
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(PUGIXML REQUIRED IMPORTED_TARGET pugixml)
find_package(CLI11 CONFIG REQUIRED)  # libcli11-dev

# The hosted diagnostic and Expected<T> (mien/firmware/diagnostic.hpp,
# docs/errors.md): header only, for every hosted reader of user input.
add_library(mien_diagnostic INTERFACE)
target_include_directories(mien_diagnostic INTERFACE include)
target_link_libraries(mien_diagnostic INTERFACE mien_engine)

add_subdirectory(speech)  # espeak-ng, visemes, phones, TextGrid, WAV (hosted)

add_library(mien_frontend STATIC src/frontend/auto_signals.cpp src/frontend/emotion.cpp src/frontend/generate.cpp src/frontend/markup.cpp src/frontend/seconds.cpp src/frontend/speech_plan.cpp src/frontend/commands.cpp
  src/frontend/source_map.cpp src/frontend/names.cpp src/frontend/plan_builder.cpp src/frontend/rehearsal.cpp
  src/frontend/signals.cpp src/frontend/trace.cpp
  src/frontend/markup/element_reader.cpp src/frontend/markup/timing.cpp src/frontend/markup/signal_attributes.cpp
  src/frontend/markup/config_tag.cpp src/frontend/markup/movement_tag.cpp src/frontend/markup/emotion_display_tag.cpp
  src/frontend/markup/phoneme_tag.cpp src/frontend/markup/blink_tag.cpp src/frontend/markup/convsignal_tag.cpp
  src/frontend/markup/gaze_tag.cpp src/frontend/markup/head_tag.cpp
  src/frontend/cue_script.cpp)
target_include_directories(mien_frontend PUBLIC include)
target_link_libraries(mien_frontend PUBLIC mien_firmware mien_speech mien_cue_encoder PRIVATE mien_warnings mien_hal_file PkgConfig::PUGIXML)

find_package(Threads REQUIRED)
# Boards as data (TOML, hosted) and the hardware output stages (issue 9).
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
add_library(mien_board STATIC board/src/board_toml.cpp)
target_include_directories(mien_board PUBLIC board/include)
target_link_libraries(mien_board PUBLIC mien_engine mien_diagnostic PRIVATE mien_warnings mien_firmware mien_hal_file PkgConfig::TOMLPP)
add_library(mien_output STATIC output/src/servo_map.cpp output/src/hid_link.cpp output/src/hid_writer.cpp
                               output/src/servo_output.cpp output/src/led_face.cpp output/src/max7219_driver.cpp
                               output/src/led_output.cpp)
target_include_directories(mien_output PUBLIC output/include)
target_link_libraries(mien_output PUBLIC mien_board mien_hal mien_hal_hid_protocol PRIVATE mien_warnings)

add_subdirectory(export)  # ARKit / Live Link / glTF / Oculus visemes (hosted)

add_executable(mien src/cli/main.cpp src/cli/compile.cpp src/cli/export_command.cpp src/cli/hardware_commands.cpp)
target_link_libraries(mien PRIVATE mien_frontend mien_hal_file mien_export mien_output mien_hal_hid mien_hal_gpiod
                                   mien_hal_host Threads::Threads)
target_compile_definitions(mien PRIVATE MIEN_BOARDS_DIR="${CMAKE_SOURCE_DIR}/boards")
# The simulator's subcommands (render, plot, play) and the sim backend.
target_sources(mien PRIVATE src/cli/sim_session.cpp src/cli/render_command.cpp src/cli/plot_command.cpp
                            src/cli/play_command.cpp)
target_link_libraries(mien PRIVATE mien_sim mien_hal_sim)
# sim/ is configured after firmware/: ask at generate time whether the
# window library exists (it needs SDL2, optional in cross builds).
target_link_libraries(mien PRIVATE $<$<TARGET_EXISTS:mien_sim_window>:mien_sim_window>)
target_compile_definitions(mien PRIVATE $<$<TARGET_EXISTS:mien_sim_window>:MIEN_HAVE_SDL2>)
target_link_libraries(mien PRIVATE mien_warnings CLI11::CLI11)
