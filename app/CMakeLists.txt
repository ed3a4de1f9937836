add_executable(motionstyle motionstyle_main.cpp cli_info.cpp cli_convert.cpp json_writer.cpp
  cli_train.cpp cli_evaluate.cpp)
target_link_libraries(motionstyle PRIVATE ms_io ms_model ms_warnings)

# The Qt 6 + VTK studio (VTK arrives through ms_render, privately).
if(MS_BUILD_STUDIO)
  add_executable(motionstyle-studio studio_main.cpp)
  target_link_libraries(motionstyle-studio PRIVATE ms_widgets ms_render ms_io ms_warnings)
endif()
