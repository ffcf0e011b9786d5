# The cue format (firmware/target/cue): round trip through the hosted front-end,
# corrupt cues, a deterministic random-mutation run; `mien compile` / `mien
# frames FILE.cue` through the CLI (the libFuzzer target fuzz_cue: tests/fuzz).
# On a bare-metal board: the cue player image, one per script, whose hash
# under qemu must equal the host's.
if(MIEN_BAREMETAL)
  mien_add_cue_image(m4_cue_demo SCRIPT ${CMAKE_SOURCE_DIR}/examples/demo.xml)                  # movements, 4 channels
  mien_add_cue_image(m4_cue_all_channels SCRIPT scripts/all-channels.xml)                       # 6 channels, config, speech
  mien_add_cue_image(m4_cue_speech SCRIPT ${CMAKE_SOURCE_DIR}/examples/paper-figure7.xml)       # speech + emotions
  mien_add_cue_image(m4_cue_long SCRIPT ${CMAKE_SOURCE_DIR}/examples/paragraph.xml)             # 40 s of speech
  mien_add_cue_image(m4_cue_worst_tick SCRIPT ${CMAKE_SOURCE_DIR}/tests/bench/scripts/worst-tick.xml)  # the worst tick: every channel dense, 45 ms phones
  # The comparison can fail: the demo image against another script's hash.
  add_test(NAME m4_cue_hash_check_fails_on_a_different_script
    COMMAND bash ${MIEN_COMMON_BOARD_DIR}/check-cue-image.sh --qemu ${MIEN_QEMU_SYSTEM_ARM} --machine ${MIEN_M4_QEMU_MACHINE}
      --timeout 60 --mien ${MIEN_HOST_MIEN} --script ${CMAKE_SOURCE_DIR}/examples/paper-figure7.xml $<TARGET_FILE:m4_cue_demo>)
  set_tests_properties(m4_cue_hash_check_fails_on_a_different_script PROPERTIES WILL_FAIL TRUE TIMEOUT 90 LABELS "m4;qemu;cue")
  return()
endif()
mien_add_test(mien_cue_tests PREFIX "cue." SOURCES cue_test.cpp LIBS mien_compose mien_hal_file
              DEFINITIONS MIEN_EXAMPLES="${CMAKE_SOURCE_DIR}/examples" MIEN_CUE_SCRIPTS="${CMAKE_CURRENT_SOURCE_DIR}/scripts")

# `mien compile` / `mien frames FILE.cue` through the CLI: tests/firmware/cli (cli.cue).

# The libFuzzer target fuzz_cue is in tests/fuzz.
