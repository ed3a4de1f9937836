# ms_model: pose features, dataset pipeline (Eigen only) and the LibTorch networks (torch PRIVATE:
# no public header includes torch, so that Qt and VTK code never sees its macros).
find_package(Torch REQUIRED)
set(MS_TORCH_VERSION "${Torch_VERSION}" PARENT_SCOPE) # the studio's Help > About

add_library(ms_model STATIC
  features.cpp
  model_rig.cpp
  style_sources.cpp
  dataset.cpp
  model_file.cpp
  networks.cpp
  training_loop.cpp
  trainer.cpp
  stylizer_networks.cpp
  stylizer_trainer.cpp
  stylizer.cpp
  classifier.cpp
  foot_cleanup.cpp
  metrics.cpp
  evaluation.cpp
  kinematic_judge.cpp
  motion_measures.cpp
  synthetic_clip.cpp
  tsne.cpp
  style_map.cpp
  distributed.cpp
)
target_link_libraries(ms_model PUBLIC ms_io PRIVATE ms_warnings ${TORCH_LIBRARIES})
# Only the torch translation units pay for the torch flags; the Eigen-only files stay light.
separate_arguments(ms_torch_flags UNIX_COMMAND "${TORCH_CXX_FLAGS}")
target_compile_options(ms_model PRIVATE ${ms_torch_flags})
# The shipped models, relative to the running program's folder: bin/ (motionstyle-studio, and every
# program of the build tree) or the helper's (motionstyle-model, installed). See CMakeLists.txt.
set_source_files_properties(stylizer.cpp PROPERTIES COMPILE_DEFINITIONS
  "MS_MODELS_FROM_BIN=\"${MS_MODELS_FROM_BIN}\";MS_MODELS_FROM_HELPER=\"${MS_MODELS_FROM_HELPER}\"")
