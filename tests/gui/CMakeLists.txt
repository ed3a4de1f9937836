# The studio's GUI tests, render tests and fps benchmark (included from tests/CMakeLists.txt when
# MS_BUILD_STUDIO is on).

# Benchmark, not a ctest: xvfb-run -a -s "-screen 0 1920x1080x24" build/bin/bench_studio_fps
add_executable(bench_studio_fps bench_studio_fps.cpp)
target_link_libraries(bench_studio_fps PRIVATE ms_widgets ms_render ms_io ms_warnings ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS bench_studio_fps MODULES ${VTK_LIBRARIES})
target_compile_definitions(bench_studio_fps PRIVATE
  MS_SHARED_DATA="${MS_SHARED_DATA}" MS_ASSIMP_MODELS="${MS_ASSIMP_MODELS}")

# GUI tests under Xvfb (skipped with code 77 without a display).
ms_add_qtest(NAME tst_studio_ui SOURCES tst_studio_ui.cpp LIBS ms_widgets LABELS gui ENV QT_QPA_PLATFORM=xcb)
# Help > About against `motionstyle-studio --version` and resources/licence-models.txt.
target_compile_definitions(tst_studio_ui PRIVATE MS_STUDIO="$<TARGET_FILE:motionstyle-studio>"
                           MS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tst_studio_ui motionstyle-studio)
set_tests_properties(tst_studio_ui PROPERTIES SKIP_RETURN_CODE 77)

# Render tests against tests/baselines/*.png (F3D's protocol; see tst_render.cpp).
ms_add_qtest(NAME tst_render SOURCES tst_render.cpp LIBS ms_widgets LABELS gui ENV QT_QPA_PLATFORM=xcb)
target_compile_definitions(tst_render PRIVATE MS_BASELINE_DIR="${PROJECT_SOURCE_DIR}/tests/baselines")
set_tests_properties(tst_render PROPERTIES SKIP_RETURN_CODE 77)

# The style dock with the shipped models, against `motionstyle stylize` run as a process.
ms_add_qtest(NAME tst_studio_stylize SOURCES tst_studio_stylize.cpp LIBS ms_widgets LABELS gui
             ENV QT_QPA_PLATFORM=xcb QTEST_FUNCTION_TIMEOUT=900000)
target_compile_definitions(tst_studio_stylize PRIVATE MS_CLI="$<TARGET_FILE:motionstyle>")
add_dependencies(tst_studio_stylize motionstyle)
set_tests_properties(tst_studio_stylize PROPERTIES SKIP_RETURN_CODE 77)

# The workspace: undo/redo, project files, autosave restore and the results' actions, with the
# shipped models.
ms_add_qtest(NAME tst_studio_workspace SOURCES tst_studio_workspace.cpp LIBS ms_widgets LABELS gui
             ENV QT_QPA_PLATFORM=xcb QTEST_FUNCTION_TIMEOUT=900000)
set_tests_properties(tst_studio_workspace PROPERTIES SKIP_RETURN_CODE 77)

# The Style Map dock on a generated library, against `motionstyle map` run as a process, and the
# headless `motionstyle-studio --map DIR --screenshot`.
ms_add_qtest(NAME tst_studio_map SOURCES tst_studio_map.cpp LIBS ms_widgets LABELS gui
             ENV QT_QPA_PLATFORM=xcb QTEST_FUNCTION_TIMEOUT=900000)
target_compile_definitions(tst_studio_map PRIVATE MS_CLI="$<TARGET_FILE:motionstyle>"
                           MS_STUDIO="$<TARGET_FILE:motionstyle-studio>")
add_dependencies(tst_studio_map motionstyle motionstyle-studio)
set_tests_properties(tst_studio_map PROPERTIES SKIP_RETURN_CODE 77)
if(MS_HAVE_SHARED_DATA)
  add_test(NAME tst_studio_map_data COMMAND tst_studio_map headlessMapOfDataset2)
  set_tests_properties(tst_studio_map_data PROPERTIES LABELS "gui;data" TIMEOUT 900 SKIP_RETURN_CODE 77
                       ENVIRONMENT "QT_QPA_PLATFORM=xcb;MS_DATA_TESTS=1;QTEST_FUNCTION_TIMEOUT=900000")
endif()

# Live strength and interpolation sliders against runNow and `motionstyle stylize --towards`.
ms_add_qtest(NAME tst_studio_live SOURCES tst_studio_live.cpp LIBS ms_widgets LABELS gui
             ENV QT_QPA_PLATFORM=xcb QTEST_FUNCTION_TIMEOUT=900000)
target_compile_definitions(tst_studio_live PRIVATE MS_CLI="$<TARGET_FILE:motionstyle>")
add_dependencies(tst_studio_live motionstyle)
set_tests_properties(tst_studio_live PROPERTIES SKIP_RETURN_CODE 77)

# The body-mix dock and the export dialog with the shipped models.
ms_add_qtest(NAME tst_studio_mix SOURCES tst_studio_mix.cpp LIBS ms_widgets LABELS gui
             ENV QT_QPA_PLATFORM=xcb QTEST_FUNCTION_TIMEOUT=900000)
set_tests_properties(tst_studio_mix PROPERTIES SKIP_RETURN_CODE 77)

# The studio as a workbench: the clock, cameras, colours, titles, framing, window size, File > Open,
# linked following cameras, refused drops, export and start-up, with the shipped models.
ms_add_qtest(NAME tst_studio_workbench SOURCES tst_studio_workbench.cpp LIBS ms_widgets LABELS gui
             ENV QT_QPA_PLATFORM=xcb QTEST_FUNCTION_TIMEOUT=900000)
set_tests_properties(tst_studio_workbench PROPERTIES SKIP_RETURN_CODE 77)

# The studio's windows share one X display under .ci/with-xvfb, and the tests that type into them need
# their window to be the active one: two of them at once would take the keyboard from each other.
set_tests_properties(tst_studio_ui tst_studio_stylize tst_studio_workspace tst_studio_map tst_studio_live
                     tst_studio_mix tst_studio_workbench PROPERTIES RESOURCE_LOCK x_display_keyboard)
