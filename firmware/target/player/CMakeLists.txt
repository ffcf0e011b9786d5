# The bare-metal cue player: plays the cue linked into flash (mien_cue_start
# .. mien_cue_end, see mien_add_cue_image in boards/common) at the board's
# tick rate and reports its hash, tick statistics and footprint.
add_library(mien_cue_player OBJECT cue_player.cpp)
target_link_libraries(mien_cue_player PUBLIC mien_cue mien_firmware_loop mien_engine mien_hal_baremetal PRIVATE mien_warnings)
target_compile_definitions(mien_cue_player PRIVATE MIEN_CPU_HZ=${MIEN_M4_CPU_HZ})
