# The `mien` command: argument parsing (CLI11), stdout and exit codes. The
# commands are a library so the benchmarks and tests can call them in-process.
find_package(CLI11 CONFIG REQUIRED)  # libcli11-dev
find_package(Threads REQUIRED)

add_library(mien_cli STATIC
  commands/script.cpp commands/trace.cpp commands/compile.cpp commands/export.cpp commands/face_morph.cpp commands/hardware.cpp
  commands/servo.cpp
  commands/sim_session.cpp commands/render.cpp commands/render_board.cpp commands/render_stills.cpp commands/plot.cpp commands/play.cpp)
target_include_directories(mien_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mien_cli PUBLIC mien_compose mien_export mien_rig mien_sim mien_hal_sim mien_hal_file
                                      mien_hal_hid mien_hal_gpiod mien_hal_gpiod_fake mien_hal_serial mien_hal_host Threads::Threads
                               PRIVATE mien_warnings)
if(TARGET mien_live)  # nlohmann-json: mien serve
  target_sources(mien_cli PRIVATE commands/serve.cpp)
  target_link_libraries(mien_cli PUBLIC mien_live)
  target_compile_definitions(mien_cli PUBLIC MIEN_HAVE_LIVE)
endif()
if(TARGET mien_sim_window)  # SDL2: optional in cross builds
  target_link_libraries(mien_cli PRIVATE mien_sim_window)
  target_compile_definitions(mien_cli PRIVATE MIEN_HAVE_SDL2)
endif()

add_executable(mien main.cpp)
target_link_libraries(mien PRIVATE mien_cli mien_warnings CLI11::CLI11)
# No precompiled CLI11 (MIEN_PCH): its validators are objects compiled in
# every source that sees the header, so a PCH would add them to the commands
# that do not include it (script.cpp: 2.8 s -> 11.4 s CPU).
