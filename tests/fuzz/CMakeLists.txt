# fuzz_bvh: libFuzzer target for the BVH reader and the reader/writer round trip (clang only).
# Configure (see docs/benchmarks.md):
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DMS_BUILD_FUZZERS=ON \
#     -DMS_SANITIZER=address,undefined -DMS_BUILD_STUDIO=OFF
#   cmake --build build-fuzz --target fuzz_bvh fuzz_bvh_seeds -j2
#   build-fuzz/tests/fuzz/fuzz_bvh build-fuzz/fuzz-corpus/bvh build-fuzz/tests/fuzz/seed-corpus \
#     -dict=tests/fuzz/bvh.dict -max_total_time=600 -rss_limit_mb=2048 -max_len=65536 -jobs=1
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MS_BUILD_FUZZERS needs clang (configure with CC=clang CXX=clang++)")
endif()
if(NOT MS_SANITIZER)
  message(WARNING "MS_BUILD_FUZZERS without MS_SANITIZER: configure with -DMS_SANITIZER=address,undefined "
                  "so that the library under test is built with the sanitizers")
endif()

# Coverage instrumentation for the code under test: ms_io gets the fuzzer's compile-time hooks
# (MS_SANITIZER already adds -fsanitize=... to every target of the build). UB aborts at once so
# that libFuzzer keeps the input.
set(ms_fuzz_compile_flags -fsanitize=fuzzer-no-link -fno-sanitize-recover=all -fno-omit-frame-pointer)
target_compile_options(ms_io PRIVATE ${ms_fuzz_compile_flags})

add_executable(fuzz_bvh fuzz_bvh.cpp)
target_link_libraries(fuzz_bvh PRIVATE ms_io ms_warnings)
target_compile_options(fuzz_bvh PRIVATE -fsanitize=fuzzer ${ms_fuzz_compile_flags})
target_link_options(fuzz_bvh PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_bvh PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF) # no Qt in here

# fuzz_assimp: our glTF/FBX/Collada import path (Assimp's readers in a contained child process, then the
# decoding of what it sends and our clip building).
add_executable(fuzz_assimp fuzz_assimp.cpp)
target_link_libraries(fuzz_assimp PRIVATE ms_io ms_warnings)
target_compile_options(fuzz_assimp PRIVATE -fsanitize=fuzzer ${ms_fuzz_compile_flags})
target_link_options(fuzz_assimp PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_assimp PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)

# fuzz_frame_grid: the frame grid found from key times (io/frame_grid.h), on arbitrary float times and
# on keys sampled from a frame time and count (both picked by the input). Needs no seeds:
#   build-fuzz/bin/fuzz_frame_grid build-fuzz/fuzz-corpus/frame_grid -max_total_time=300 -max_len=4096
add_executable(fuzz_frame_grid fuzz_frame_grid.cpp)
target_link_libraries(fuzz_frame_grid PRIVATE ms_io ms_warnings)
target_compile_options(fuzz_frame_grid PRIVATE -fsanitize=fuzzer ${ms_fuzz_compile_flags})
target_link_options(fuzz_frame_grid PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_frame_grid PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)

# Its seeds: small animated samples of Debian's assimp-testmodels, each prefixed with the byte that
# picks its reader (0 FBX, 1 glTF, 2 GLB, 3 Collada). The samples hold no small animated GLB; the
# fuzzer reaches the GLB reader from the others' bytes. Run it with -max_len=262144 (the FBX seeds
# are 110 and 190 KB):
#   build-fuzz/bin/fuzz_assimp build-fuzz/fuzz-corpus/assimp build-fuzz/tests/fuzz/seed-corpus-assimp \
#     -max_total_time=600 -rss_limit_mb=2048 -max_len=262144 -timeout=10 -jobs=1
set(ms_assimp_seed_dir "${CMAKE_CURRENT_BINARY_DIR}/seed-corpus-assimp")
file(MAKE_DIRECTORY "${ms_assimp_seed_dir}")
foreach(pair "0;FBX/huesitos.fbx" "0;FBX/animation_with_skeleton.fbx" "1;glTF2/simple_skin/simple_skin.gltf"
             "3;Collada/box_nested_animation.dae")
  list(GET pair 0 selector)
  list(GET pair 1 relative)
  if(EXISTS "${MS_ASSIMP_MODELS}/${relative}")
    get_filename_component(stem "${relative}" NAME)
    file(READ "${MS_ASSIMP_MODELS}/${relative}" hex HEX)
    string(LENGTH "${hex}" hex_length)
    if(hex_length LESS 524288) # 256 KB, the run's -max_len
      file(WRITE "${ms_assimp_seed_dir}/${stem}.hex" "0${selector}${hex}")
      execute_process(COMMAND xxd -r -p "${ms_assimp_seed_dir}/${stem}.hex" "${ms_assimp_seed_dir}/${stem}")
      file(REMOVE "${ms_assimp_seed_dir}/${stem}.hex")
    endif()
  endif()
endforeach()

# --- seed corpus (generated under the build dir, never committed) --------------------------------
# Real files cut to a few frames (Frames: rewritten), plus small hand-written edge cases.
set(ms_seed_dir "${CMAKE_CURRENT_BINARY_DIR}/seed-corpus")
file(MAKE_DIRECTORY "${ms_seed_dir}")

# Writes the hierarchy and the first `frames` motion lines of `source` to `target`.
function(ms_cut_bvh source target frames)
  file(READ "${source}" text LIMIT 200000)
  string(FIND "${text}" "Frame Time:" at)
  if(at LESS 0)
    return()
  endif()
  string(SUBSTRING "${text}" 0 ${at} head)
  string(SUBSTRING "${text}" ${at} -1 tail)
  string(REGEX REPLACE "Frames:[ \t]*[0-9]+" "Frames: ${frames}" head "${head}")
  set(out "${head}")
  foreach(i RANGE ${frames}) # the Frame Time line, then `frames` lines
    string(FIND "${tail}" "\n" nl)
    if(nl LESS 0)
      break()
    endif()
    math(EXPR cut "${nl} + 1")
    string(SUBSTRING "${tail}" 0 ${cut} line)
    string(SUBSTRING "${tail}" ${cut} -1 tail)
    string(APPEND out "${line}")
  endforeach()
  file(WRITE "${target}" "${out}")
endfunction()

file(GLOB ms_seed_sources "${MS_ASSIMP_MODELS}/BVH/*.bvh")
list(SORT ms_seed_sources)
if(EXISTS "${MS_SHARED_DATA}/bandai-namco/dataset-2/data")
  file(GLOB ms_bandai "${MS_SHARED_DATA}/bandai-namco/dataset-2/data/*.bvh")
  list(SORT ms_bandai)
  list(LENGTH ms_bandai n)
  if(n GREATER 0)
    list(GET ms_bandai 0 first_bandai)
    list(APPEND ms_seed_sources "${first_bandai}")
  endif()
endif()
foreach(src IN LISTS ms_seed_sources)
  get_filename_component(stem "${src}" NAME_WE)
  ms_cut_bvh("${src}" "${ms_seed_dir}/${stem}_3frames.bvh" 3)
endforeach()

file(WRITE "${ms_seed_dir}/tiny.bvh"
  "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
  "\tJOINT Spine\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
  "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 5 0\n\t\t}\n\t}\n}\n"
  "MOTION\nFrames: 2\nFrame Time: 0.0333333\n"
  "0 90 0 0 0 0 10 20 30\n1.5 -90.25 1e-3 -0 +2 45 -10 -20 -30\n")
string(ASCII 239 187 191 ms_bom) # UTF-8 BOM
file(WRITE "${ms_seed_dir}/edge_cases.bvh"
  "${ms_bom}hierarchy\r\nroot Root Name:with.dots {\r\n  offset 1 2 3\r\n  channels 4 Yrotation Xposition Xrotation Zrotation\r\n"
  "  End Site tip\r\n  {\r\n    OFFSET 0 0 1\r\n  }\r\n}\r\nROOT Second\r\n{\r\n  OFFSET 0 0 0\r\n  CHANNELS 0\r\n}\r\n"
  "motion\r\nFrames : 3\r\nFrame Time : 0\r\n1 2 3 4\r\n5 6 7 8\r\n9 10 11 12\r\n13 14 15 16\r\n")
file(WRITE "${ms_seed_dir}/no_channels.bvh"
  "HIERARCHY\nROOT A\n{\n\tOFFSET 0 0 0\n\tCHANNELS 0\n}\nMOTION\nFrames: 4\nFrame Time: 0.01\n")

# 300 nested joints: past BvhReadOptions::maxDepth (256), which the mutations alone did not reach.
set(ms_deep "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 1 Zrotation\n")
set(ms_deep_close "")
foreach(i RANGE 1 300)
  string(APPEND ms_deep "JOINT J${i}\n{\nOFFSET 0 1 0\n")
  string(APPEND ms_deep_close "}\n")
endforeach()
file(WRITE "${ms_seed_dir}/deep_nesting.bvh" "${ms_deep}${ms_deep_close}}\nMOTION\nFrames: 1\nFrame Time: 0.01\n5\n")

add_custom_target(fuzz_bvh_seeds COMMENT "seed corpus in ${ms_seed_dir} (written at configure time)")

# cmake --build build-fuzz --target fuzz_bvh_run: the 10-minute run documented in docs/benchmarks.md.
set(ms_fuzz_work "${PROJECT_BINARY_DIR}/fuzz-corpus/bvh")
add_custom_target(fuzz_bvh_run
  COMMAND ${CMAKE_COMMAND} -E make_directory "${ms_fuzz_work}" "${PROJECT_BINARY_DIR}/fuzz-artifacts"
  COMMAND $<TARGET_FILE:fuzz_bvh> "${ms_fuzz_work}" "${ms_seed_dir}" -dict=${CMAKE_CURRENT_SOURCE_DIR}/bvh.dict
          -max_total_time=600 -rss_limit_mb=2048 -max_len=65536 -jobs=1 -print_final_stats=1
          -artifact_prefix=${PROJECT_BINARY_DIR}/fuzz-artifacts/
  DEPENDS fuzz_bvh
  WORKING_DIRECTORY "${PROJECT_BINARY_DIR}"
  USES_TERMINAL)
