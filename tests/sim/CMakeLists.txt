# The simulator: rendering tests on image statistics, golden pixel hashes
# (host and arm64 must match), the CLI (render/plot/play) and the benchmark.
add_executable(mien_sim_golden golden_frames.cpp)
target_link_libraries(mien_sim_golden PRIVATE mien_warnings mien_sim)
add_test(NAME sim.golden_pixels_match
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/golden/compare-output.sh ${CMAKE_CURRENT_SOURCE_DIR}/golden-hashes.txt
                 -- ${MIEN_EMULATOR} $<TARGET_FILE:mien_sim_golden>)

if(NOT MIEN_FULL_TESTS)
  return()
endif()

mien_add_test(mien_sim_tests PREFIX "sim." SOURCES render_test.cpp sim_sink_test.cpp plot_test.cpp contact_sheet_test.cpp morph_targets_test.cpp preview_test.cpp LIBS mien_sim mien_hal_sim)

# The expression sheet (rest and the six emotion displays at their apex,
# played through the front-end) and the tests of what each region shows.
add_executable(mien_sim_expressions expression_sheet.cpp)
target_link_libraries(mien_sim_expressions PRIVATE mien_warnings mien_test_fatal_hook mien_sim mien_hal_sim mien_compose)
mien_add_test(mien_sim_expression_tests PREFIX "sim." SOURCES expression_test.cpp smoothness_test.cpp LIBS mien_sim mien_hal_sim mien_compose)

# render, plot and play through the CLI: tests/firmware/cli (cli.sim).

if(MIEN_BENCH)
  add_executable(mien_sim_bench sim_bench.cpp)
  target_link_libraries(mien_sim_bench PRIVATE mien_warnings mien_sim)
  add_test(NAME bench.sim_runs COMMAND mien_sim_bench 20 1 160 120)
endif()
