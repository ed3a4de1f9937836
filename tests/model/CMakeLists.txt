# ms_model suites. tst_features links no torch code paths beyond ms_model's static archive.
ms_add_qtest(NAME tst_features SOURCES tst_features.cpp LIBS ms_model LABELS unit)
target_compile_definitions(tst_features PRIVATE MS_MODELS_DIR="${PROJECT_SOURCE_DIR}/resources/models")
if(MS_HAVE_SHARED_DATA)
  # The same suite's Bandai-Namco case, which reads ../shared/data.
  add_test(NAME tst_features_data COMMAND tst_features recoversBandaiClips)
  set_tests_properties(tst_features_data PROPERTIES LABELS data ENVIRONMENT "QT_QPA_PLATFORM=offscreen;MS_DATA_TESTS=1;QTEST_FUNCTION_TIMEOUT=900000")
endif()
ms_add_qtest(NAME tst_networks SOURCES tst_networks.cpp LIBS ms_model LABELS unit)
ms_add_qtest(NAME tst_metrics SOURCES tst_metrics.cpp LIBS ms_model LABELS unit)
# t-SNE of the style map (Eigen only) and trustworthiness.
ms_add_qtest(NAME tst_tsne SOURCES tst_tsne.cpp LIBS ms_model LABELS unit)
# A user's skeleton onto the model's and back (model_rig), on generated CMU and Bandai-Namco clips.
ms_add_qtest(NAME tst_model_rig SOURCES tst_model_rig.cpp LIBS ms_model LABELS unit)
# train/evaluate through the motionstyle executable.
# Several small trainings run as processes: allow more than Qt Test's 5 minutes per test function on a
# loaded 2-core machine.
ms_add_qtest(NAME tst_model_cli SOURCES tst_model_cli.cpp LIBS ms_model LABELS unit ENV QTEST_FUNCTION_TIMEOUT=900000)
target_compile_definitions(tst_model_cli PRIVATE MS_CLI="$<TARGET_FILE:motionstyle>"
                           MS_MODELS_DIR="${PROJECT_SOURCE_DIR}/resources/models" MS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tst_model_cli motionstyle)
find_package(ZLIB REQUIRED) # the style map's PNG, checked chunk by chunk
target_link_libraries(tst_model_cli PRIVATE ZLIB::ZLIB)
if(MS_HAVE_SHARED_DATA)
  add_test(NAME tst_model_cli_data COMMAND tst_model_cli shippedModelsReproduceTheCard)
  set_tests_properties(tst_model_cli_data PROPERTIES LABELS data TIMEOUT 900
                       ENVIRONMENT "QT_QPA_PLATFORM=offscreen;MS_DATA_TESTS=1;QTEST_FUNCTION_TIMEOUT=900000")
  add_test(NAME tst_evaluate_data COMMAND tst_model_cli shippedEvaluationMatchesTheResults)
  set_tests_properties(tst_evaluate_data PROPERTIES LABELS data TIMEOUT 1800
                       ENVIRONMENT "QT_QPA_PLATFORM=offscreen;MS_DATA_TESTS=1;QTEST_FUNCTION_TIMEOUT=1800000")
  add_test(NAME tst_map_data COMMAND tst_model_cli styleMapOfDataset2)
  set_tests_properties(tst_map_data PROPERTIES LABELS data TIMEOUT 900
                       ENVIRONMENT "QT_QPA_PLATFORM=offscreen;MS_DATA_TESTS=1;QTEST_FUNCTION_TIMEOUT=900000")
  add_test(NAME tst_stylize_data COMMAND tst_model_cli shippedStylizersOnABandaiWalk)
  set_tests_properties(tst_stylize_data PROPERTIES LABELS data TIMEOUT 900
                       ENVIRONMENT "QT_QPA_PLATFORM=offscreen;MS_DATA_TESTS=1;QTEST_FUNCTION_TIMEOUT=900000")
endif()
ms_add_qtest(NAME tst_stylizer SOURCES tst_stylizer.cpp LIBS ms_model LABELS unit ENV QTEST_FUNCTION_TIMEOUT=900000)
# The evaluation's style and content classifiers: a tiny one trained on generated gaits; the shipped
# ones on dataset-2's test split (data).
ms_add_qtest(NAME tst_classifier SOURCES tst_classifier.cpp LIBS ms_model LABELS unit ENV QTEST_FUNCTION_TIMEOUT=900000)
target_compile_definitions(tst_classifier PRIVATE MS_MODELS_DIR="${PROJECT_SOURCE_DIR}/resources/models")
if(MS_HAVE_SHARED_DATA)
  add_test(NAME tst_classifier_data COMMAND tst_classifier shippedClassifiersOnTheTestSplit)
  set_tests_properties(tst_classifier_data PROPERTIES LABELS data TIMEOUT 900
                       ENVIRONMENT "QT_QPA_PLATFORM=offscreen;MS_DATA_TESTS=1;QTEST_FUNCTION_TIMEOUT=900000")
endif()
# The studio's slider path (model::LiveStylizer) against Stylizer::stylize on the shipped models and
# CMU 01_01 (skips without assimp-testmodels).
ms_add_qtest(NAME tst_live_stylizer SOURCES tst_live_stylizer.cpp LIBS ms_model LABELS unit ENV QTEST_FUNCTION_TIMEOUT=900000)
target_compile_definitions(tst_live_stylizer PRIVATE MS_MODELS_DIR="${PROJECT_SOURCE_DIR}/resources/models")
# Data-parallel training (--distributed): two ranks started by the test on loopback against one
# process with the whole batch, the launcher's environment, rank 0 as the only writer, a missing peer.
ms_add_qtest(NAME tst_distributed SOURCES tst_distributed.cpp LIBS ms_model LABELS cluster ENV QTEST_FUNCTION_TIMEOUT=900000)
target_compile_definitions(tst_distributed PRIVATE MS_CLI="$<TARGET_FILE:motionstyle>" MS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tst_distributed motionstyle)
# The same under `srun -n 2 --overcommit` on a throw-away Slurm (tests/cluster/slurm_loopback.sh; skips
# without slurm-wlm, munge or root).
add_test(NAME tst_distributed_srun COMMAND tst_distributed srunMatchesOneProcess)
set_tests_properties(tst_distributed_srun PROPERTIES LABELS cluster TIMEOUT 900
                     ENVIRONMENT "QT_QPA_PLATFORM=offscreen;MS_SLURM_TESTS=1;QTEST_FUNCTION_TIMEOUT=900000")
# The evaluation's second judge (kinematic statistics, logistic regression) and the measures of what a
# result kept of its content (hand peaks, heading of travel, path length), on generated clips.
ms_add_qtest(NAME tst_kinematic_judge SOURCES tst_kinematic_judge.cpp LIBS ms_model LABELS unit)
ms_add_qtest(NAME tst_motion_measures SOURCES tst_motion_measures.cpp LIBS ms_model LABELS unit)
# The style map's style-code/action entanglement figure on hand-placed points.
ms_add_qtest(NAME tst_entanglement SOURCES tst_entanglement.cpp LIBS ms_model LABELS unit)
# Stylization quality (laterality of one-hand actions, the path of walks) on real clips through
# `motionstyle stylize --batch` with the shipped models: label "quality" (and "data": it reads
# ../shared/data); `ctest -L quality` runs both.
if(MS_HAVE_SHARED_DATA)
  ms_add_qtest(NAME tst_quality SOURCES tst_quality.cpp LIBS ms_model LABELS quality)
  target_compile_definitions(tst_quality PRIVATE MS_CLI="$<TARGET_FILE:motionstyle>")
  add_dependencies(tst_quality motionstyle)
  # The suite itself only skips without MS_DATA_TESTS: its two cases run as the tests below.
  set_tests_properties(tst_quality PROPERTIES DISABLED ON)
  add_test(NAME tst_quality_laterality COMMAND tst_quality oneHandActionsKeepTheirHands)
  add_test(NAME tst_quality_path COMMAND tst_quality pathsAreKept)
  set_tests_properties(tst_quality_laterality tst_quality_path PROPERTIES LABELS "quality;data" TIMEOUT 3600
                       ENVIRONMENT "QT_QPA_PLATFORM=offscreen;MS_DATA_TESTS=1;QTEST_FUNCTION_TIMEOUT=3600000")
endif()
