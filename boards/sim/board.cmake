# Host simulator board: hosted build on the PC, frames go to the file/CSV sink
# (the software mesh renderer joins in a later issue).
set(MIEN_BAREMETAL OFF)
