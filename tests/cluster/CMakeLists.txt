# Tests on a single-node Slurm started on 127.0.0.1 by slurm_loopback.sh (label cluster); they skip
# where slurm-wlm or munge are not installed.
add_test(NAME tst_stylize_slurm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tst_stylize_slurm.sh)
set_tests_properties(tst_stylize_slurm PROPERTIES LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 900
  ENVIRONMENT "MOTIONSTYLE=$<TARGET_FILE:motionstyle>;MS_SOURCE_DIR=${PROJECT_SOURCE_DIR};MS_ASSIMP_MODELS=${MS_ASSIMP_MODELS};MS_TEST_OUTPUT=${CMAKE_CURRENT_BINARY_DIR}/output")
