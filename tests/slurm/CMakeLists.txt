# A real one-node SLURM cluster on localhost (munged, slurmctld, slurmd under a temporary directory):
# talus submit, scancel of an array task, resubmission, collate, and the same bits as talus run.
# Label `slurm` (ctest -L slurm, or -LE slurm to leave it out); exit 77 = skipped (SLURM cannot be
# installed or started here; the reason is printed).
add_test(NAME slurm_submit
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:talus> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_submit PROPERTIES LABELS slurm TIMEOUT 900 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
