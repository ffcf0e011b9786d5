# The one error idiom (docs/errors.md): Result<T, E>, MIEN_TRY, the hosted
# diagnostic and the exit codes.
mien_add_test(mien_errors_tests PREFIX "errors." SOURCES result_test.cpp diagnostic_test.cpp
  LIBS mien_engine mien_cue mien_base mien_firmware
  DEFINITIONS MIEN_DEATH_TEST_STYLE="$<IF:$<BOOL:${CMAKE_CROSSCOMPILING}>,fast,threadsafe>"
  PROPERTIES LABELS "errors")
