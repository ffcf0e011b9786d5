# Test suites. Hosted boards: GoogleTest suites, the golden and determinism
# checks, the CLI tests. Bare-metal boards: the engine's plans as qemu images.
set(MIEN_EMULATOR ${CMAKE_CROSSCOMPILING_EMULATOR})
# The slowest suites (cli.contract, engine.Golden.RandomDensePlans) run about
# one case in MIEN_TEST_SAMPLE, chosen by a fixed hash: 4 under the
# sanitizers and under a cross build's emulator (qemu-aarch64), where they
# cost the most (docs/performance.md, "CI time"); their whole sets are the
# *.full tests, labelled long and left out of the normal run (ctest --preset
# host-asan-long / rpi-arm64-long, scripts/long-tests). 1 (everything) in
# every other preset: host runs both whole sets natively, and rpi-arm64's
# determinism checks (the plan, example and pixel hashes) are not sampled.
if(MIEN_SANITIZE OR CMAKE_CROSSCOMPILING)
  set(MIEN_TEST_SAMPLE 4)
else()
  set(MIEN_TEST_SAMPLE 1)
endif()

add_library(mien_test_plans STATIC engine/plans/plans.cpp)
target_include_directories(mien_test_plans PUBLIC engine/plans)
target_link_libraries(mien_test_plans PUBLIC mien_firmware)
# No -fno-rtti here: its sinks and sources are called from the tick loop's
# library, and UBSan's vptr check (host-asan) rejects objects whose vtables
# were emitted without RTTI. The bare-metal toolchain turns RTTI off for all.
target_link_libraries(mien_test_plans PRIVATE mien_warnings)
target_compile_options(mien_test_plans PRIVATE -fno-exceptions)

if(MIEN_BAREMETAL)
  # The plans on the Cortex-M4 image must print exactly what the host prints.
  mien_add_m4_image(mien_plans_m4 SOURCES engine/plans/run_plans_m4.cpp LIBS mien_test_plans mien_hal_baremetal)
  mien_add_qemu_test(engine.plans_match_host mien_plans_m4 EXPECTED_FILE ${CMAKE_CURRENT_SOURCE_DIR}/golden/plan-hashes.txt)
  add_subdirectory(firmware/target/cue)  # the cue player images against the host's hashes
  add_subdirectory(firmware/target/hid_device)  # the HID device core against the emulator's output
  return()
endif()

find_package(GTest REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
include(GoogleTest)

# The engine's fatal hook for test binaries (mien_add_test links it). An
# OBJECT library: its definition goes into every binary that links it.
add_library(mien_test_fatal_hook OBJECT engine/fatal_hook.cpp)
target_link_libraries(mien_test_fatal_hook PRIVATE mien_warnings)

# GoogleTest's headers precompiled once for every mien_add_test() target
# (MIEN_PCH, cmake/mien.cmake): same flags in every test of a preset.
add_library(mien_test_pch OBJECT support/pch.cpp)
target_link_libraries(mien_test_pch PRIVATE mien_warnings GTest::gtest)
mien_precompile(mien_test_pch <gtest/gtest.h> <string> <vector> <sstream> <fstream> <memory> <algorithm>)

# Cross-architecture determinism: the same plans, the same hashes.
add_executable(mien_plans engine/plans/run_plans_hosted.cpp)
target_link_libraries(mien_plans PRIVATE mien_warnings mien_test_plans)
add_test(NAME engine.plans_match_golden
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden/compare-output.sh
                 ${CMAKE_CURRENT_SOURCE_DIR}/golden/plan-hashes.txt -- ${MIEN_EMULATOR} $<TARGET_FILE:mien_plans>)
add_test(NAME cli.example_hashes_match_golden
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden/check-example-hashes.sh
                 ${CMAKE_CURRENT_SOURCE_DIR}/golden/example-hashes.txt ${CMAKE_SOURCE_DIR} -- ${MIEN_EMULATOR} $<TARGET_FILE:mien>)
mien_test_cost(cli.example_hashes_match_golden 33)

# The simulator (golden pixel hashes are a determinism check: before the cut).
add_subdirectory(sim)

# The cue format in every hosted preset: host-clang and host-o0 check the
# round trip too. The CLI tests: cli.contract is a determinism check too.
add_subdirectory(firmware/target/cue)
add_subdirectory(firmware/cli)

# libFuzzer targets (clang: the host-clang preset), a few seconds each in ctest.
add_subdirectory(fuzz)

if(NOT MIEN_FULL_TESTS)
  return()
endif()

add_library(mien_reference STATIC engine/reference/paper_reference.cpp)
target_include_directories(mien_reference PUBLIC engine/reference)
target_link_libraries(mien_reference PUBLIC mien_engine PRIVATE mien_warnings)

mien_add_test(mien_engine_tests PREFIX "engine."
  SOURCES engine/fixed_test.cpp engine/q14_lanes_test.cpp engine/ring_rng_conflicts_test.cpp engine/engine_api_test.cpp
          engine/golden_test.cpp engine/lips_test.cpp engine/late_speech_test.cpp engine/resume_after_cut_test.cpp engine/generators_test.cpp
          engine/generators_blinks_test.cpp engine/generators_gaze_test.cpp engine/generators_head_test.cpp
  LIBS mien_reference mien_firmware INCLUDES engine
  PROPERTIES ENVIRONMENT "MIEN_TEST_SAMPLE=${MIEN_TEST_SAMPLE}")
mien_discovered_test_cost(engine.Golden.RandomDensePlans 26)
if(MIEN_TEST_SAMPLE GREATER 1)
  # The whole set of random plans, for the long runs (scripts/long-tests).
  add_test(NAME engine.Golden.RandomDensePlans.full
           COMMAND mien_engine_tests --gtest_filter=Golden.RandomDensePlans)
  set_tests_properties(engine.Golden.RandomDensePlans.full PROPERTIES LABELS long ENVIRONMENT "MIEN_TEST_SAMPLE=1")
endif()

if(NOT MIEN_SANITIZE)
  # Interposes malloc; ASan owns malloc in the sanitizer build.
  mien_add_test(mien_alloc_tests PREFIX "alloc." SOURCES engine/alloc_test.cpp LIBS mien_firmware INCLUDES engine)
endif()

# The firmware's rooms, each tested in the folder that mirrors it.
add_subdirectory(firmware/target/loop)
add_subdirectory(firmware/target/hid_device)
add_subdirectory(firmware/host/base)
add_subdirectory(firmware/host/script)
add_subdirectory(firmware/host/compose)
add_subdirectory(firmware/host/speech)
add_subdirectory(firmware/host/export)
add_subdirectory(firmware/host/rig)
add_subdirectory(firmware/host/live)

add_subdirectory(hal)    # HAL protocol models: the HID protocol and device emulator

# Not a test: the emotion rules' levels for docs/emotion.md's figure.
add_executable(mien_emotion_levels support/tools/emotion_levels.cpp)
target_link_libraries(mien_emotion_levels PRIVATE mien_warnings mien_test_fatal_hook mien_script)

add_subdirectory(soak)   # the soak hour (scripts/soak) and its short version
add_subdirectory(bad-input)  # the bad-input corpus: exit 2 and the right line for each mistake

if(MIEN_BENCH)
  add_subdirectory(bench)
endif()
