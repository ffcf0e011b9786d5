# The tick loop (firmware/target/loop): pacing on a fake clock, feeding, the
# run-to-end / rehearse / paced entry points.
mien_add_test(mien_loop_tests PREFIX "loop." SOURCES pacing_test.cpp LIBS mien_firmware INCLUDES ${CMAKE_SOURCE_DIR}/tests/engine ${CMAKE_SOURCE_DIR}/tests/support)
mien_add_test(mien_live_source_tests PREFIX "loop.live." SOURCES live_plan_source_test.cpp LIBS mien_firmware INCLUDES ${CMAKE_SOURCE_DIR}/tests/engine)
