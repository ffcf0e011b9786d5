# Board files (issue 9): the shipped boards, every error at its line and
# column, and the hardware commands end to end.
mien_add_test(mien_board_tests PREFIX "board." SOURCES board_file_test.cpp LIBS mien_board
              DEFINITIONS MIEN_BOARDS_DIR="${CMAKE_SOURCE_DIR}/boards")

add_test(NAME board.hardware_cli
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_hardware_cli.py
                 --mien $<TARGET_FILE:mien> --boards ${CMAKE_SOURCE_DIR}/boards --examples ${CMAKE_SOURCE_DIR}/examples
                 --emulator "${MIEN_EMULATOR}")
