# The application, in three rooms (firmware/README.md): target/ runs on every
# board (freestanding), host/ adds what PCs and Linux boards run, cli/ is the
# `mien` command.
add_subdirectory(target)
if(MIEN_BAREMETAL)
  return()
endif()
add_subdirectory(host)
add_subdirectory(cli)
