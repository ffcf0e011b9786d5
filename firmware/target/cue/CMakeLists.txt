# The compiled cue format's decoder (freestanding, every board); the encoder
# is hosted (firmware/host/compose). docs/cue-format.md has the layout.
add_library(mien_cue STATIC src/crc32.cpp src/decoder.cpp)
target_include_directories(mien_cue PUBLIC include)
target_link_libraries(mien_cue PUBLIC mien_engine mien_firmware_loop PRIVATE mien_warnings)  # -fno-exceptions -fno-rtti come from the bare-metal toolchain
