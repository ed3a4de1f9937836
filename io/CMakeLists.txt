# ms_io: the clip model, rotation maths, BVH reader/writer, Assimp import/export, binary FBX export,
# joint maps and retargeting, JSON reading and writing. No Qt.
add_library(ms_io STATIC
  error.cpp
  rotation.cpp
  clip.cpp
  kinematics.cpp
  body_side.cpp
  foot_contact.cpp
  file_io.cpp
  bvh_reader.cpp
  bvh_writer.cpp
  clip_file.cpp
  frame_grid.cpp
  assimp_import.cpp
  assimp_contained.cpp
  assimp_export.cpp
  export_common.cpp
  fbx_writer.cpp
  json.cpp
  json_writer.cpp
  joint_map.cpp
  retarget.cpp
  body_mix.cpp
)
target_include_directories(ms_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ms_io PUBLIC Eigen3::Eigen PRIVATE ms_warnings assimp::assimp)
