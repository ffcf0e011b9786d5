# The live session (firmware/host/live): the wire format and line splitting.
# End to end through `mien serve`: tests/firmware/cli/test_serve.py (cli.serve).
if(TARGET mien_live)
  mien_add_test(mien_live_tests PREFIX "live." SOURCES protocol_test.cpp marks_test.cpp interrupt_test.cpp say_from_rest_test.cpp
                audio_schedule_test.cpp placement_test.cpp idle_head_test.cpp look_test.cpp realtime_test.cpp LIBS mien_live)
endif()
