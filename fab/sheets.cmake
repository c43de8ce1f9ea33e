# The sheet renderer (issue 6, "Sheets"): fab/src/sheet_output.cpp. Cairo draws the sheets (PNG
# raster, PDF and SVG) with its label font read by FreeType, OpenImageIO reads textures and writes
# the PNGs with their resolution.
# Both stay private: sheet_drawing.hpp and sheet_output.hpp include neither.
list(APPEND PAPERCRAFT_FAB_SOURCES src/sheet_output.cpp)
list(APPEND PAPERCRAFT_FAB_PRIVATE_DEPS PkgConfig::CAIRO PkgConfig::CAIRO_FT OpenImageIO::OpenImageIO)
