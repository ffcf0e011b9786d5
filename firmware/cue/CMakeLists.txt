# The compiled cue format: decoder (freestanding, every board) and encoder
# (hosted, for `mien compile`). docs/cue-format.md has the layout.
add_library(mien_cue STATIC src/crc32.cpp src/decoder.cpp)
target_include_directories(mien_cue PUBLIC include)
target_link_libraries(mien_cue PUBLIC mien_engine mien_firmware_loop PRIVATE mien_warnings)  # -fno-exceptions -fno-rtti come from the bare-metal toolchain

if(NOT MIEN_BAREMETAL)
  add_library(mien_cue_encoder STATIC src/encoder.cpp)
  target_link_libraries(mien_cue_encoder PUBLIC mien_cue mien_diagnostic PRIVATE mien_warnings)
endif()
