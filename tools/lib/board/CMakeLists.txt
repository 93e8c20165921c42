# tools/lib/board: the board file of `hpe run --board` (where the camera and GPIO lines are).
hpe_tool_library(hpe_tools_board SOURCES board_file.cpp)
