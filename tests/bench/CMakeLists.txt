# bench_bvh: BVH reading throughput (ours from files, ours in memory, Assimp 5.2, from_chars ceiling).
# A plain executable, not a ctest test: run it by hand, see docs/benchmarks.md.
add_executable(bench_bvh bench_bvh.cpp)
target_link_libraries(bench_bvh PRIVATE ms_io assimp::assimp ms_warnings)
target_compile_definitions(bench_bvh PRIVATE
  MS_BENCH_DEFAULT_DATA="${MS_SHARED_DATA}/bandai-namco/dataset-2")
set_target_properties(bench_bvh PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF) # no Qt in here

# bench_retarget: round-trip errors, foot skating and speed of retargeting on real clips
# (docs/benchmarks.md). Links the model library for the model skeleton's rig only.
add_executable(bench_retarget bench_retarget.cpp)
target_link_libraries(bench_retarget PRIVATE ms_model ms_io ms_warnings)
target_compile_definitions(bench_retarget PRIVATE
  MS_BENCH_DEFAULT_DATA="${MS_SHARED_DATA}/bandai-namco/dataset-2")
set_target_properties(bench_retarget PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)

# bench_live: one live update of the studio's strength and interpolation sliders on two 10-second
# clips, against the full restyle (docs/benchmarks.md, README's speed section).
add_executable(bench_live bench_live.cpp)
target_link_libraries(bench_live PRIVATE ms_stylize_job ms_session ms_model ms_io ms_warnings)
target_compile_definitions(bench_live PRIVATE
  MS_BENCH_DEFAULT_DATA="${MS_SHARED_DATA}/bandai-namco/dataset-2" MS_BENCH_CMU="${MS_ASSIMP_MODELS}/BVH/01_01.bvh")
set_target_properties(bench_live PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)
