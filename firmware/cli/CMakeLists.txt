# The `mien` command: argument parsing (CLI11, main.cpp only), stdout and exit codes. The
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

# main.cpp registers every command's options: the only source that compiles
# CLI11 (about 8 s of CPU a source at -O2; the commands take plain structs).
add_executable(mien main.cpp)
target_link_libraries(mien PRIVATE mien_cli mien_warnings CLI11::CLI11)
