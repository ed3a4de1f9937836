# The motionstyle command line, run as a user would: exit codes, stdout, stderr, files written.
ms_add_qtest(NAME tst_cli SOURCES tst_cli.cpp LIBS ms_io LABELS unit)
target_compile_definitions(tst_cli PRIVATE MS_CLI="$<TARGET_FILE:motionstyle>" MS_PROJECT_VERSION="${PROJECT_VERSION}")
if(MS_BUILD_STUDIO)
  target_compile_definitions(tst_cli PRIVATE MS_STUDIO="$<TARGET_FILE:motionstyle-studio>")
  add_dependencies(tst_cli motionstyle-studio)
endif()
add_dependencies(tst_cli motionstyle)
if(MS_HAVE_SHARED_DATA)
  # The same suite's Bandai-Namco cases, which read ../shared/data.
  add_test(NAME tst_cli_data COMMAND tst_cli bandaiClipInfo bandaiConvertRoundTrip bandaiHeightIsTheSkeletons)
  set_tests_properties(tst_cli_data PROPERTIES LABELS data ENVIRONMENT "QT_QPA_PLATFORM=offscreen;MS_DATA_TESTS=1")
endif()

# The man pages (app/CMakeLists.txt, built when help2man is there) against the programs' --help.
if(TARGET man)
  ms_add_qtest(NAME tst_man_pages SOURCES tst_man_pages.cpp LIBS Qt6::Core LABELS unit)
  target_compile_definitions(tst_man_pages PRIVATE MS_CLI="$<TARGET_FILE:motionstyle>"
    MS_MAN_DIR="${PROJECT_BINARY_DIR}/man" MS_LICENCE="${PROJECT_SOURCE_DIR}/resources/licence-models.txt")
  if(MS_BUILD_STUDIO)
    target_compile_definitions(tst_man_pages PRIVATE MS_STUDIO="$<TARGET_FILE:motionstyle-studio>")
  endif()
  add_dependencies(tst_man_pages man)
endif()

# stylize --batch: failed.csv, resume, --jobs and --shard against single-clip runs (CMU clips, shipped model).
ms_add_qtest(NAME tst_stylize_batch SOURCES tst_stylize_batch.cpp LIBS ms_io LABELS unit ENV QTEST_FUNCTION_TIMEOUT=900000)
target_compile_definitions(tst_stylize_batch PRIVATE MS_CLI="$<TARGET_FILE:motionstyle>")
add_dependencies(tst_stylize_batch motionstyle)
