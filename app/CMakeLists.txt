# The command line: motionstyle (clip commands, no LibTorch) and motionstyle-model (the model
# commands, which motionstyle starts in its place), sharing the argument scanner and io's JSON writer.
add_library(ms_cli STATIC cli_common.cpp)
target_link_libraries(ms_cli PUBLIC ms_io PRIVATE ms_warnings) # ms_io: the JSON writer

add_executable(motionstyle motionstyle_main.cpp cli_info.cpp cli_convert.cpp)
target_link_libraries(motionstyle PRIVATE ms_cli ms_io ms_warnings)
# --version: the one version is the project's (CMakeLists.txt, project()).
target_compile_definitions(motionstyle PRIVATE MS_VERSION="${PROJECT_VERSION}")

# The style map's PNG is written with zlib, not Qt: LibTorch brings Qt 5 into this process.
find_package(ZLIB REQUIRED)
add_executable(motionstyle-model motionstyle_model_main.cpp cli_train.cpp cli_evaluate.cpp
  cli_evaluate_stylizer.cpp cli_stylize.cpp cli_stylize_batch.cpp stylize_clip.cpp cli_retarget.cpp cli_bench.cpp cli_map.cpp png_canvas.cpp)
target_link_libraries(motionstyle-model PRIVATE ms_cli ms_io ms_model ms_warnings ZLIB::ZLIB)
add_dependencies(motionstyle motionstyle-model) # building motionstyle gives every command

# The Qt 6 + VTK studio (VTK arrives through ms_render, privately).
if(MS_BUILD_STUDIO)
  add_executable(motionstyle-studio studio_main.cpp)
  target_link_libraries(motionstyle-studio PRIVATE ms_widgets ms_render ms_io ms_warnings)
  target_compile_definitions(motionstyle-studio PRIVATE MS_VERSION="${PROJECT_VERSION}")
endif()

# A build-tree `evaluate stylizer` finds the Bandai-Namco folders beside the checkout when they are
# there (they are never copied into the repository).
set(MS_DEFAULT_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data/bandai-namco" CACHE PATH
    "Default data folder of 'motionstyle evaluate stylizer'")
set_source_files_properties(cli_evaluate_stylizer.cpp PROPERTIES
  COMPILE_DEFINITIONS "MS_DEFAULT_DATA_DIR=\"${MS_DEFAULT_DATA_DIR}\"")

# The Slurm array job of `stylize --batch --shard` (README: Batch stylization).
include(GNUInstallDirs)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/resources/slurm/stylize-array.sbatch
        DESTINATION ${CMAKE_INSTALL_DATADIR}/motionstyle/slurm)
