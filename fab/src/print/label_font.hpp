#pragma once
// The one font face of everything fab prints with Cairo (sheets, booklet): DejaVu Sans.

#include <cairo.h>

namespace papercraft::fab::detail {

/// Made once per process (sheet_output.cpp); Cairo keeps its reference until the process ends.
cairo_font_face_t* label_font_face();

}  // namespace papercraft::fab::detail
