# viz/: VTK conversion, .vtp files and offscreen renders; images through OpenImageIO. Nothing
# below viz includes VTK (DESIGN.md §2).
papercraft_add_module(viz
  SOURCES src/vtk_export.cpp src/render.cpp src/field_render.cpp  # field_render: issue 7
  PUBLIC_DEPS papercraft::model papercraft::common
  PRIVATE_DEPS ${VTK_LIBRARIES} OpenImageIO::OpenImageIO)
vtk_module_autoinit(TARGETS papercraft_viz MODULES ${VTK_LIBRARIES})
