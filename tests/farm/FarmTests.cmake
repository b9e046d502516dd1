# The render farm on a real, throw-away single-node Slurm cluster (tests/farm/farm_test.sh):
# tools/slurm-submit renders tests/scenes/farm_orbit.toml as a 3-task array and a video job; the
# frames must equal those of one process (PNG bytes, EXR pixels and header) and the mp4 hold every
# frame. Needs root and slurm-wlm + munge (tools/install-deps; CI runs as root): without them it
# fails, unless NEBULA_FARM_ALLOW_SKIP=1 (then exit 77, skipped). The lock: one such cluster at a
# time (two would work, on other ports, but share 2 cores). The script stops itself after 120 s;
# TIMEOUT is above that so that its trap, not ctest's kill, stops the daemons.
add_test(NAME farm.slurm_array
         COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/farm_test.sh $<TARGET_FILE:nebula>
                 ${PROJECT_SOURCE_DIR}/tools/slurm-submit ${CMAKE_CURRENT_LIST_DIR}/../scenes/farm_orbit.toml)
set_tests_properties(farm.slurm_array PROPERTIES LABELS farm TIMEOUT 180 SKIP_RETURN_CODE 77
                     RESOURCE_LOCK nebula_slurm_local_cluster)
