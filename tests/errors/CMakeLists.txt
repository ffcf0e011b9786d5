# The one error idiom (docs/errors.md): Result<T, E>, MIEN_TRY, the hosted
# diagnostic and the exit codes.
add_executable(mien_errors_tests result_test.cpp diagnostic_test.cpp ../engine/fatal_hook.cpp)
target_link_libraries(mien_errors_tests PRIVATE mien_engine mien_cue mien_diagnostic mien_firmware GTest::gtest GTest::gtest_main)
target_compile_options(mien_errors_tests PRIVATE ${MIEN_WARNINGS})
target_compile_definitions(mien_errors_tests PRIVATE
  MIEN_DEATH_TEST_STYLE="$<IF:$<BOOL:${CMAKE_CROSSCOMPILING}>,fast,threadsafe>")
gtest_discover_tests(mien_errors_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "errors." PROPERTIES LABELS "errors")
