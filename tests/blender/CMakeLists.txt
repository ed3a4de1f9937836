# The Blender add-on (resources/blender) in Blender, with the command line and the packed zip of this
# build; skipped where blender is not installed. Blender's Python BVH import and export of CMU 01_01
# take minutes on a loaded machine: longer limits than the suites' defaults.
ms_add_qtest(NAME tst_blender_addon SOURCES tst_blender_addon.cpp LIBS ms_io LABELS interop
             ENV QTEST_FUNCTION_TIMEOUT=1200000)
set_tests_properties(tst_blender_addon PROPERTIES TIMEOUT 1800)
target_compile_definitions(tst_blender_addon PRIVATE MS_TESTS_SOURCE="${PROJECT_SOURCE_DIR}/tests"
  MS_CLI="$<TARGET_FILE:motionstyle>" MS_BLENDER_DIR="${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/motionstyle/blender")
add_dependencies(tst_blender_addon motionstyle ms_blender_addon)
