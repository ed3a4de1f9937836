add_executable(motionstyle motionstyle_main.cpp cli_info.cpp cli_convert.cpp json_writer.cpp)
target_link_libraries(motionstyle PRIVATE ms_io ms_warnings)
