# The tick loop every board shares: plan sources, the feeder and the paced
# loop. Freestanding (no heap, no exceptions): built for hosted and
# bare-metal boards alike.
add_library(mien_firmware_loop STATIC src/plan_source.cpp src/feeder.cpp src/tick_loop.cpp
                               src/live_plan_source.cpp)  # the live session's queue (mien serve)
target_include_directories(mien_firmware_loop PUBLIC include)
target_link_libraries(mien_firmware_loop PUBLIC mien_engine mien_hal PRIVATE mien_warnings)  # -fno-exceptions -fno-rtti come from the bare-metal toolchain
