# Raspberry Pi class Linux board (arm64): hosted build, same front-end and CLI.
set(MIEN_BAREMETAL OFF)
