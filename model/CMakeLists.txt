# ms_model: pose features, dataset pipeline (Eigen only) and the LibTorch networks (torch PRIVATE:
# no public header includes torch; reference-engineering.md 2b, pitfalls 13-14).
find_package(Torch REQUIRED)

add_library(ms_model STATIC
  features.cpp
  dataset.cpp
  model_file.cpp
  networks.cpp
  trainer.cpp
)
target_link_libraries(ms_model PUBLIC ms_io PRIVATE ms_warnings ${TORCH_LIBRARIES})
# Only the torch translation units pay for the torch flags; the Eigen-only files stay light.
separate_arguments(ms_torch_flags UNIX_COMMAND "${TORCH_CXX_FLAGS}")
target_compile_options(ms_model PRIVATE ${ms_torch_flags})
