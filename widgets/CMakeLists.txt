# ms_widgets: the main window and its panels. Qt Widgets only: no VTK header is included here; the
# viewport comes from ms_render's SceneView.
add_library(ms_widgets STATIC
  clip_loader.cpp
  main_window.cpp
  timeline.cpp
  message_bar.cpp
)
target_include_directories(ms_widgets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ms_widgets PUBLIC ms_render ms_io Qt6::Widgets PRIVATE ms_warnings)
