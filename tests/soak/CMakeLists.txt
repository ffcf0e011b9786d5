# The soak test (docs/reliability.md, "Soak"): mien_soak plays generated
# scripts of all six channels through one engine and checks every tick;
# soak.short runs two simulated minutes, scripts/soak the hour.
add_library(mien_soak_lib STATIC chunk_source.cpp invariants.cpp script_generator.cpp soak_runner.cpp tick_recorder.cpp)
target_include_directories(mien_soak_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mien_soak_lib PUBLIC mien_compose PRIVATE mien_warnings)

# heap_probe.cpp replaces the global operator new: in the executable only.
add_executable(mien_soak soak_main.cpp heap_probe.cpp)
target_link_libraries(mien_soak PRIVATE mien_warnings mien_test_fatal_hook mien_soak_lib)

mien_add_test(mien_soak_tests PREFIX "soak."
  SOURCES invariants_test.cpp script_generator_test.cpp signed_combination_test.cpp open_findings_test.cpp heap_probe.cpp
  LIBS mien_soak_lib DEFINITIONS MIEN_SOAK_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")

# Two simulated minutes (a few seconds). No wall-clock check here: tick
# times depend on the machine's load (the hour-long soak, scripts/soak,
# keeps the time ratio; docs/performance.md reports it).
add_test(NAME soak.short
         COMMAND mien_soak 2 --seed 1 --out ${CMAKE_CURRENT_BINARY_DIR}/out/short --time-ratio off)
# Seed 3: another priority and the paper's rule (one seed in three; seed 1
# plays the default, graded).
add_test(NAME soak.short_other_priority
         COMMAND mien_soak 1 --seed 3 --out ${CMAKE_CURRENT_BINARY_DIR}/out/short3 --time-ratio off)

# The heap and time checks can fail: a leak of 4 KiB a chunk and ticks that
# get slower (on a fake clock: deterministic) must each be reported (the
# exit status is 1 either way; the message says which check caught it).
add_test(NAME soak.detects_heap_growth
         COMMAND mien_soak 6 --seed 2 --out ${CMAKE_CURRENT_BINARY_DIR}/out/leak --inject-leak 4096)
set_tests_properties(soak.detects_heap_growth PROPERTIES PASS_REGULAR_EXPRESSION "FAILED seed 2: the heap grew by")
add_test(NAME soak.detects_slower_ticks
         COMMAND mien_soak 1 --seed 2 --out ${CMAKE_CURRENT_BINARY_DIR}/out/slow --inject-slowdown)
set_tests_properties(soak.detects_slower_ticks PROPERTIES PASS_REGULAR_EXPRESSION "FAILED seed 2: time per tick grew")

# mien serve --listen under random requests from TCP and WebSocket clients
# (tests/soak/serve_soak.py; scripts/soak --serve runs it for 10 minutes).
# A few seconds here; the refused items it allows are the known race of an
# interrupt placed on a stale head (docs/live.md, "Not yet").
# The soak watches the server process's own memory, so it runs where mien
# runs natively (a cross build's mien is tested by cli.serve and
# cli.serve_net under the emulator); under ASan the quarantine keeps up to
# 256 MB of freed memory resident, so there only a leak beyond that fails.
if(TARGET mien_live AND NOT CMAKE_CROSSCOMPILING)
  set(serve_soak_rss 16)
  if(MIEN_SANITIZE)
    set(serve_soak_rss 512)
  endif()
  add_test(NAME soak.serve_short
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/serve_soak.py --mien $<TARGET_FILE:mien>
                   --seconds 6 --allow-refused 5 --rss-growth ${serve_soak_rss})
  # say plays through SDL's audio: the dummy driver paces it like a sound card here.
  set_tests_properties(soak.serve_short PROPERTIES ENVIRONMENT "SDL_AUDIODRIVER=dummy")
  mien_test_cost(soak.serve_short 15)
endif()
