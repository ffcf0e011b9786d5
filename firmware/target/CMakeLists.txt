# What every board runs, freestanding (no heap, no exceptions, no OS): the
# paced tick loop, the cue format's decoder, the device side of HID v1 and,
# on bare metal, the player.
add_subdirectory(loop)  # plan sources, feeder, run_paced, exit codes
add_subdirectory(cue)   # the compiled cue: format and decoder
add_subdirectory(hid_device)  # a HID servo controller's firmware core (the HID emulator is built on it)

# engine + HAL interfaces + the loop: what a board's application links.
add_library(mien_firmware INTERFACE)
target_link_libraries(mien_firmware INTERFACE mien_engine mien_hal mien_firmware_loop)

if(MIEN_BAREMETAL)
  add_subdirectory(player)  # the bare-metal cue player (mien_add_cue_image)
endif()
