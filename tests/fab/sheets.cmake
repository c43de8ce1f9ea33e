# Tests of the sheet renderer (fab/src/sheet_output.cpp): they read the written PNG, PDF and SVG
# files back (OpenImageIO for the PNGs).
papercraft_add_gtest(test_sheet_output SOURCES test_sheet_output.cpp LIBS papercraft::fab
  OpenImageIO::OpenImageIO)
