# widgets/session/: everything of a studio session that is not a widget, namespace ms::session: the
# document (clip library, the one clock, view options), clip loading, the workspace (what is being
# styled, undo, project files, autosave) and the jobs run for them off the GUI thread (stylizing,
# the style map). The widgets are views of it and drive it; nothing here includes QWidget or VTK,
# so its tests need no display.
#
# ms_session: the document, clip loading and the workspace.
add_library(ms_session STATIC
  clip_library.cpp
  clip_loader.cpp
  clock.cpp
  document.cpp
  view_options.cpp
  workspace.cpp
)
target_include_directories(ms_session PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ms_session PUBLIC ms_render_core ms_io Qt6::Core PRIVATE Qt6::Concurrent ms_warnings)

# ms_stylize_job: restyling off the GUI thread (the shipped stylizers through ms_model). Qt Core only;
# a library of its own so that the document's tests do not load LibTorch.
add_library(ms_stylize_job STATIC stylize_job.cpp workspace_stylizer.cpp result_mix.cpp)
target_include_directories(ms_stylize_job PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ms_stylize_job PUBLIC ms_session ms_model Qt6::Core PRIVATE ms_warnings)

# ms_style_map_job: the style map (t-SNE of the library's style codes) off the GUI thread. Qt Core
# only, beside ms_stylize_job for the same reason.
add_library(ms_style_map_job STATIC style_map_job.cpp)
target_include_directories(ms_style_map_job PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ms_style_map_job PUBLIC ms_model Qt6::Core PRIVATE ms_warnings)
