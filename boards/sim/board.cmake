# Host simulator board: hosted build on the PC, frames go to the file/CSV sink
# (the software mesh renderer lives in sim/).
set(MIEN_BAREMETAL OFF)
