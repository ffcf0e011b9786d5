find_package(benchmark REQUIRED)
add_executable(mien_engine_bench engine_bench.cpp)
target_link_libraries(mien_engine_bench PRIVATE mien_warnings mien_firmware benchmark::benchmark)
add_executable(mien_callgrind_ticks callgrind_ticks.cpp)
target_link_libraries(mien_callgrind_ticks PRIVATE mien_warnings mien_firmware)
# The benchmark binaries must keep working: a short run of each is a test.
add_test(NAME bench.callgrind_driver_runs COMMAND mien_callgrind_ticks 300)
add_test(NAME bench.benchmark_runs COMMAND mien_engine_bench --benchmark_min_time=0.01)
add_executable(mien_speech_cost speech_cost.cpp)
target_link_libraries(mien_speech_cost PRIVATE mien_warnings mien_cli)
add_test(NAME bench.speech_cost_runs
         COMMAND mien_speech_cost ${CMAKE_SOURCE_DIR}/examples/paragraph.txt ${CMAKE_SOURCE_DIR}/examples/paragraph.xml 1)
# The worst tick (docs/performance.md): adversarial plans, per-tick ns natively and
# exact instructions per tick under callgrind (worst_tick.py).
add_executable(mien_worst_tick worst_tick.cpp)
target_link_libraries(mien_worst_tick PRIVATE mien_warnings mien_firmware)
add_test(NAME bench.worst_tick_runs COMMAND mien_worst_tick 1 1)
