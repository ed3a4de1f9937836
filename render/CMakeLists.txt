# ms_render: the VTK scene and the Qt 6 GL widget that hosts it. VTK is PRIVATE: no public header
# includes it (render/vtk/ holds the VTK-facing internals).
add_library(ms_render STATIC
  motion_analysis.cpp
  palette.cpp
  skeleton_geometry.cpp
  scene_view.cpp
  vtk/ground.cpp
  vtk/scene.cpp
  vtk/skeleton_actor.cpp
  vtk/vtkMsOutputWindow.cpp
  vtk/vtkMsTurntableStyle.cpp
)
target_include_directories(ms_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ms_render
  PUBLIC ms_io Qt6::Gui Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets
  PRIVATE ${VTK_LIBRARIES} ms_warnings)
# Without it vtkRenderWindow::New() and friends return null (reference-engineering.md pitfall 3).
vtk_module_autoinit(TARGETS ms_render MODULES ${VTK_LIBRARIES})
