# The tick loop (firmware/target/loop): pacing on a fake clock, feeding, the
# run-to-end / rehearse / paced entry points.
# RunPaced.NoDriftOverASimulatedDay plays 8.64 million engine ticks: about a
# second at -O2, minutes at -O0 under ASan + UBSan (host-asan). Those builds
# leave it out (MIEN_NO_DAY_OF_TICKS) instead of reporting it skipped; the
# pacer's own day and the counter-wrap test run there.
set(loop_definitions "")
if(MIEN_SANITIZE OR CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(loop_definitions MIEN_NO_DAY_OF_TICKS)
endif()
mien_add_test(mien_loop_tests PREFIX "loop." SOURCES pacing_test.cpp just_in_time_test.cpp LIBS mien_firmware INCLUDES ${CMAKE_SOURCE_DIR}/tests/engine ${CMAKE_SOURCE_DIR}/tests/support
  DEFINITIONS ${loop_definitions})
mien_add_test(mien_live_source_tests PREFIX "loop.live." SOURCES live_plan_source_test.cpp LIBS mien_firmware INCLUDES ${CMAKE_SOURCE_DIR}/tests/engine)
