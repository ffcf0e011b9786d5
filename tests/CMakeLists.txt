# Test suites. Hosted boards: GoogleTest suites, the golden and determinism
# checks, the CLI tests. Bare-metal boards: the engine's plans as qemu images.
set(MIEN_EMULATOR ${CMAKE_CROSSCOMPILING_EMULATOR})

add_library(mien_test_plans STATIC plans/plans.cpp)
target_include_directories(mien_test_plans PUBLIC plans)
target_link_libraries(mien_test_plans PUBLIC mien_firmware)
# No -fno-rtti here: its sinks and sources are called from the tick loop's
# library, and UBSan's vptr check (host-asan) rejects objects whose vtables
# were emitted without RTTI. The bare-metal toolchain turns RTTI off for all.
target_compile_options(mien_test_plans PRIVATE ${MIEN_WARNINGS} -fno-exceptions)

if(MIEN_BAREMETAL)
  # The plans on the Cortex-M4 image must print exactly what the host prints.
  mien_add_m4_image(mien_plans_m4 SOURCES plans/run_plans_m4.cpp LIBS mien_test_plans mien_hal_baremetal)
  mien_add_qemu_test(engine.plans_match_host mien_plans_m4 EXPECTED_FILE ${CMAKE_CURRENT_SOURCE_DIR}/golden/plan-hashes.txt)
  add_subdirectory(cue)  # the cue player images against the host's hashes
  return()
endif()

find_package(GTest REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
include(GoogleTest)

# Cross-architecture determinism: the same plans, the same hashes.
add_executable(mien_plans plans/run_plans_hosted.cpp)
target_link_libraries(mien_plans PRIVATE mien_test_plans)
target_compile_options(mien_plans PRIVATE ${MIEN_WARNINGS})
add_test(NAME engine.plans_match_golden
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden/compare-output.sh
                 ${CMAKE_CURRENT_SOURCE_DIR}/golden/plan-hashes.txt -- ${MIEN_EMULATOR} $<TARGET_FILE:mien_plans>)
add_test(NAME cli.example_hashes_match_golden
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden/check-example-hashes.sh
                 ${CMAKE_CURRENT_SOURCE_DIR}/golden/example-hashes.txt ${CMAKE_SOURCE_DIR} -- ${MIEN_EMULATOR} $<TARGET_FILE:mien>)
add_test(NAME cli.contract
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.py
                 --mien $<TARGET_FILE:mien> --cases ${CMAKE_CURRENT_SOURCE_DIR}/cli --examples ${CMAKE_SOURCE_DIR}/examples
                 --emulator "${MIEN_EMULATOR}")

# The simulator (golden pixel hashes are a determinism check: before the cut).
add_subdirectory(sim)

# The cue format (and its fuzz target with clang) in every hosted preset:
# host-clang and host-o0 check the round trip too.
add_subdirectory(cue)

if(NOT MIEN_FULL_TESTS)
  return()
endif()

add_library(mien_reference STATIC reference/paper_reference.cpp)
target_include_directories(mien_reference PUBLIC reference)
target_link_libraries(mien_reference PUBLIC mien_engine)

add_executable(mien_engine_tests
  engine/fixed_test.cpp
  engine/ring_rng_conflicts_test.cpp
  engine/engine_api_test.cpp
  engine/golden_test.cpp
  engine/lips_test.cpp
  engine/generators_test.cpp
  engine/fatal_hook.cpp
)
target_include_directories(mien_engine_tests PRIVATE engine)
target_link_libraries(mien_engine_tests PRIVATE mien_reference mien_firmware GTest::gtest_main)
gtest_discover_tests(mien_engine_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "engine.")

if(NOT MIEN_SANITIZE)
  # Interposes malloc; ASan owns malloc in the sanitizer build.
  add_executable(mien_alloc_tests engine/alloc_test.cpp engine/fatal_hook.cpp)
  target_include_directories(mien_alloc_tests PRIVATE engine)
  target_link_libraries(mien_alloc_tests PRIVATE mien_firmware GTest::gtest_main)
  gtest_discover_tests(mien_alloc_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "alloc.")
endif()

add_executable(mien_frontend_tests frontend/markup_test.cpp frontend/emotion_test.cpp frontend/auto_signals_test.cpp engine/fatal_hook.cpp)
target_link_libraries(mien_frontend_tests PRIVATE mien_frontend GTest::gtest_main)
target_compile_definitions(mien_frontend_tests PRIVATE MIEN_FRONTEND_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/frontend/data")
gtest_discover_tests(mien_frontend_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "frontend.")

add_subdirectory(speech)
add_subdirectory(export)

add_executable(mien_emotion_levels tools/emotion_levels.cpp engine/fatal_hook.cpp)
target_link_libraries(mien_emotion_levels PRIVATE mien_frontend)
target_compile_options(mien_emotion_levels PRIVATE ${MIEN_WARNINGS})

add_subdirectory(frontend)

add_subdirectory(hal)    # hardware outputs: HID protocol, emulators, servo and LED stages
add_subdirectory(board)  # board files and the hardware commands

add_subdirectory(loop)
add_subdirectory(errors)  # Result, MIEN_TRY, the hosted diagnostic, the exit codes

add_executable(mien_lipsync_tests lipsync/corpus_test.cpp engine/fatal_hook.cpp)
target_include_directories(mien_lipsync_tests PRIVATE engine)
target_link_libraries(mien_lipsync_tests PRIVATE mien_frontend GTest::gtest_main)
target_compile_definitions(mien_lipsync_tests PRIVATE MIEN_LIPSYNC_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/lipsync/corpus.txt"
                                                  MIEN_EXAMPLES="${CMAKE_SOURCE_DIR}/examples")
gtest_discover_tests(mien_lipsync_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "lipsync.")

add_executable(mien_corrections_tests lipsync/corrections_test.cpp engine/fatal_hook.cpp)
target_include_directories(mien_corrections_tests PRIVATE engine)
target_link_libraries(mien_corrections_tests PRIVATE mien_frontend GTest::gtest_main)
target_compile_definitions(mien_corrections_tests PRIVATE MIEN_LIPSYNC_DATA="${CMAKE_CURRENT_SOURCE_DIR}/lipsync/data")
target_compile_options(mien_corrections_tests PRIVATE ${MIEN_WARNINGS})
gtest_discover_tests(mien_corrections_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "corrections.")

if(MIEN_BENCH)
  add_subdirectory(bench)
endif()
