# Qt Test suites. Labels: unit (no display, no shared data), gui (needs an X server: run ctest under
# xvfb-run), data (reads ../shared/data; registered only where that folder exists), interop (runs
# Blender headless on our exports and with the add-on, its window under an X server when there is one;
# skips itself where blender is not installed), install (builds the
# Debian package and installs it with apt: needs root and an X server).

set(MS_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Bandai-Namco data for the 'data' tests")
set(MS_ASSIMP_MODELS "/usr/share/assimp/models" CACHE PATH "Debian's assimp-testmodels")

# ms_add_qtest(NAME n SOURCES a.cpp... LIBS l... LABELS unit|gui|data [ENV K=V...])
function(ms_add_qtest)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS;ENV" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} Qt6::Test ms_warnings)
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${T_NAME} PRIVATE
    MS_SHARED_DATA="${MS_SHARED_DATA}" MS_ASSIMP_MODELS="${MS_ASSIMP_MODELS}"
    MS_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/output")
  add_test(NAME ${T_NAME} COMMAND ${T_NAME})
  set(env ${T_ENV})
  if(NOT "gui" IN_LIST T_LABELS)
    list(APPEND env QT_QPA_PLATFORM=offscreen)
  elseif(MS_SANITIZER)
    list(APPEND env ASAN_OPTIONS=detect_leaks=0)  # Mesa and libdbus leak under Xvfb, outside our code
  endif()
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}" ENVIRONMENT "${env}" TIMEOUT 600)
endfunction()

set(MS_HAVE_SHARED_DATA OFF)
if(EXISTS "${MS_SHARED_DATA}/bandai-namco")
  set(MS_HAVE_SHARED_DATA ON)
endif()
message(STATUS "motionstyle tests: data tests ${MS_HAVE_SHARED_DATA} (${MS_SHARED_DATA})")

# --- io -------------------------------------------------------------------------------------------
ms_add_qtest(NAME tst_rotation SOURCES io/tst_rotation.cpp LIBS ms_io LABELS unit)
ms_add_qtest(NAME tst_kinematics SOURCES io/tst_kinematics.cpp LIBS ms_io LABELS unit)
ms_add_qtest(NAME tst_bvh_reader SOURCES io/tst_bvh_reader.cpp LIBS ms_io LABELS unit)
ms_add_qtest(NAME tst_bvh_round_trip SOURCES io/tst_bvh_round_trip.cpp LIBS ms_io LABELS unit)
ms_add_qtest(NAME tst_body_side SOURCES io/tst_body_side.cpp LIBS ms_io LABELS unit)
ms_add_qtest(NAME tst_foot_contact SOURCES io/tst_foot_contact.cpp LIBS ms_io LABELS unit)
ms_add_qtest(NAME tst_joint_map SOURCES io/tst_joint_map.cpp LIBS ms_io LABELS unit)
ms_add_qtest(NAME tst_retarget SOURCES io/tst_retarget.cpp LIBS ms_io LABELS unit)
ms_add_qtest(NAME tst_body_mix SOURCES io/tst_body_mix.cpp LIBS ms_io LABELS unit)
ms_add_qtest(NAME tst_json SOURCES io/tst_json.cpp LIBS ms_io LABELS unit)
if(MS_HAVE_SHARED_DATA)
  ms_add_qtest(NAME tst_bandai_data SOURCES io/tst_bandai_data.cpp LIBS ms_io LABELS data)
endif()

# --- cli ------------------------------------------------------------------------------------------
add_subdirectory(cli)
# --- cluster: a loopback Slurm (label cluster; skips without slurm-wlm and munge) -----------------
add_subdirectory(cluster)

# --- more suites are added below, one ms_add_qtest call each -----------------------------------
add_subdirectory(bench)
if(MS_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(MS_BUILD_STUDIO)
  ms_add_qtest(NAME tst_studio SOURCES gui/tst_studio.cpp LIBS ms_widgets LABELS gui ENV QT_QPA_PLATFORM=xcb)
  set_tests_properties(tst_studio PROPERTIES SKIP_RETURN_CODE 77) # 77: no X display
  if(MS_HAVE_SHARED_DATA)
    add_test(NAME tst_studio_data COMMAND tst_studio bandaiReferenceRootIsNotDrawn)
    set_tests_properties(tst_studio_data PROPERTIES LABELS "gui;data" ENVIRONMENT "QT_QPA_PLATFORM=xcb;MS_DATA_TESTS=1")
  endif()
  add_subdirectory(gui)
endif()
ms_add_qtest(NAME tst_assimp SOURCES io/tst_assimp.cpp LIBS ms_io assimp::assimp LABELS unit)
# Blender (Debian's blender package) imports our BVH/glTF/FBX exports; skipped where it is absent.
ms_add_qtest(NAME tst_blender_interop SOURCES io/tst_blender_interop.cpp LIBS ms_io LABELS interop)
target_compile_definitions(tst_blender_interop PRIVATE MS_TESTS_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}")
# The MotionStyle add-on for Blender (resources/blender) driving the command line from Blender.
add_subdirectory(blender)

# --- the Debian package: built, installed with apt, run from /usr, removed (needs root and X) -----
if(MS_BUILD_STUDIO)
  add_test(NAME tst_install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh
                                    ${PROJECT_BINARY_DIR} ${MS_ASSIMP_MODELS}/BVH/01_01.bvh)
  set_tests_properties(tst_install PROPERTIES LABELS install SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()

# --- model ----------------------------------------------------------------------------------------
add_subdirectory(model)

# --- studio document (Qt Core only, no display) -------------------------------------------------------
if(MS_BUILD_STUDIO)
  ms_add_qtest(NAME tst_document SOURCES session/tst_document.cpp LIBS ms_session LABELS unit)
  # Undo/redo, project files and autosave of the studio's workspace (no display, no model).
  ms_add_qtest(NAME tst_workspace SOURCES session/tst_workspace.cpp LIBS ms_session LABELS unit)
  # The stylize job off the GUI thread, with the shipped models (no display).
  ms_add_qtest(NAME tst_stylize_job SOURCES session/tst_stylize_job.cpp LIBS ms_stylize_job LABELS unit
               ENV QTEST_FUNCTION_TIMEOUT=900000)
  # The style map job off the GUI thread, with the shipped unsupervised stylizer (no display).
  ms_add_qtest(NAME tst_style_map_job SOURCES session/tst_style_map_job.cpp LIBS ms_style_map_job LABELS unit
               ENV QTEST_FUNCTION_TIMEOUT=900000)
endif()
