# session/: what a studio session holds and does without widgets (ms_session, ms_stylize_job,
# ms_style_map_job), Qt Core only.
add_subdirectory(session)

# ms_widgets: the main window and its panels, views of the document, and the style controller that
# drives the styling panels. Qt Widgets only: no VTK header is included here; the viewport comes from
# ms_render's SceneView.
add_library(ms_widgets STATIC
  library_panel.cpp
  main_window.cpp
  main_window_project.cpp
  style_controller.cpp
  view_sync.cpp
  shortcuts_dialog.cpp
  timeline.cpp
  message_bar.cpp
  style_panel.cpp
  results_panel.cpp
  style_map_view.cpp
  mix_panel.cpp
  export_dialog.cpp
  about_dialog.cpp
)
target_include_directories(ms_widgets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ms_widgets PUBLIC ms_session ms_stylize_job ms_style_map_job ms_render ms_io Qt6::Widgets PRIVATE ms_warnings)

# Help > About: the one version (project()), the libraries built with (MS_TORCH_VERSION from
# model/CMakeLists.txt) and the models' licence, whose one home is resources/licence-models.txt.
set_source_files_properties(about_dialog.cpp PROPERTIES COMPILE_DEFINITIONS
  "MS_VERSION=\"${PROJECT_VERSION}\";MS_VTK_VERSION=\"${VTK_VERSION}\";MS_TORCH_VERSION=\"${MS_TORCH_VERSION}\"")
qt_add_resources(ms_widgets ms_licence PREFIX "/" BASE ${PROJECT_SOURCE_DIR}/resources
                 FILES ${PROJECT_SOURCE_DIR}/resources/licence-models.txt)
