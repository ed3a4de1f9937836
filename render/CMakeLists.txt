# ms_render_core: the drawable form of a clip, its whole-clip analysis and the grid layout. Plain C++
# with Eigen and Qt Core (QRect): no VTK, no GL, testable without a display.
add_library(ms_render_core STATIC
  colour_index.cpp
  grid_layout.cpp
  motion_analysis.cpp
  skeleton_geometry.cpp
)
target_include_directories(ms_render_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ms_render_core PUBLIC ms_io Qt6::Core PRIVATE ms_warnings)

# ms_render: the VTK scene and the Qt 6 GL widget that hosts it. VTK is PRIVATE: no public header
# includes it (render/vtk/ holds the VTK-facing internals).
add_library(ms_render STATIC
  palette.cpp
  scene_view.cpp
  vtk/ground.cpp
  vtk/scene.cpp
  vtk/skeleton_actor.cpp
  vtk/vtkMsOutputWindow.cpp
  vtk/vtkMsTurntableStyle.cpp
)
target_include_directories(ms_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ms_render
  PUBLIC ms_render_core ms_io Qt6::Gui Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets
  PRIVATE ${VTK_LIBRARIES} ms_warnings)
# Without it vtkRenderWindow::New() and friends return null (VTK's object factories are registered
# by this generated initialisation).
vtk_module_autoinit(TARGETS ms_render MODULES ${VTK_LIBRARIES})
