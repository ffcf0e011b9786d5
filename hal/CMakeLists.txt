# HAL backends: one folder each, chosen by the board.
if(MIEN_BAREMETAL)
  add_subdirectory(baremetal)
endif()
