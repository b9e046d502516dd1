# Issue 15: hostile input, interrupts and scale. Every test runs its command under a timeout (a
# hang fails it), checks the exit status (2: bad input, 1 only for our own failures), that the
# message names the file (and the scene key that led there), and that the output folder holds
# nothing, or only complete files, afterwards (tests/cli/expect_clean.sh).
find_program(NEBULA_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)  # Debian's, with h5py
if(NOT NEBULA_SYSTEM_PYTHON)
    set(NEBULA_SYSTEM_PYTHON python3)
endif()
set(H ${O}/hostile)
set(HOSTILE_CLEAN ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_clean.sh)
add_test(NAME cli.hostile_inputs COMMAND ${NEBULA_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/make_hostile_inputs.py ${H})
set_tests_properties(cli.hostile_inputs PROPERTIES LABELS cli TIMEOUT 60 FIXTURES_SETUP hostile_inputs)
# add_clean_test(NAME OUTDIR EXIT REGEX ARGS...): nebula ARGS... through expect_clean.sh.
function(add_clean_test name outdir expected_exit regex)
    add_test(NAME cli.${name}
             COMMAND bash ${HOSTILE_CLEAN} ${outdir} ${expected_exit} "${regex}" ${ARGN}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(cli.${name} PROPERTIES LABELS cli TIMEOUT 120
                         FIXTURES_REQUIRED "hostile_inputs;prep_inputs;gen16;lit_h5")
endfunction()
set(NEB $<TARGET_FILE:nebula>)

# 1. PNGs libpng (through OSG) looped on forever: cut inside zTXt, a bad zTXt CRC. A sound one
#    still renders.
add_clean_test(render_milky_way_truncated_png ${H}/out-render-milky-way-truncated-png 2
               "sky-truncated-ztxt.toml: milky_way.image: .*sky-truncated-ztxt.png: cannot read the Milky Way image: truncated PNG: the zTXt chunk at byte 33 is cut short"
               ${NEB} render ${H}/sky-truncated-ztxt.toml --out ${H}/out-render-milky-way-truncated-png)
add_clean_test(render_milky_way_bad_crc_png ${H}/out-render-milky-way-bad-crc-png 2
               "sky-bad-crc.toml: milky_way.image: .*sky-bad-crc.png: cannot read the Milky Way image: corrupt PNG: CRC error in the zTXt chunk"
               ${NEB} render ${H}/sky-bad-crc.toml --out ${H}/out-render-milky-way-bad-crc-png)
add_clean_test(render_milky_way_good_png ${H}/out-render-milky-way-good-png 0 "wrote 1 frame"
               ${NEB} render ${H}/sky-good.toml --out ${H}/out-render-milky-way-good-png)

# 2. A catalogue row whose size underflows (1e-200 arcmin): the scene naming it hears why.
add_clean_test(render_catalog_size_underflow ${H}/out-render-catalog-size-underflow 2
               "tiny-catalog.toml:[0-9]+:[0-9]+: nebula\\[0\\]\\.catalog: the nebula catalogue's row for \"Tiny\" was rejected: .*nebulae-tiny.csv:3: major_arcmin 1e-200 at distance_pc 412 is [0-9.e-]+ pc across; expected a finite size >= 1e-06 pc"
               ${NEB} render ${H}/tiny-catalog.toml --out ${H}/out-render-catalog-size-underflow)
add_clean_test(info_catalog_size_underflow ${H}/out-info-catalog-size-underflow 2 "nebulae-tiny.csv:3: major_arcmin 1e-200"
               ${NEB} info ${H}/tiny-catalog.toml)

# 3. Sizes a file declares, checked before allocating: a 16 KB file declaring 1024^3..16^3 that
#    was never written; a real file over NEBULA_MEMORY_BUDGET_MIB; an image over it.
# A budget this large (1 TiB) lets the declared sizes pass, so that the emptiness is what is found.
add_clean_test(info_declared_never_written ${H}/out-info-declared-never-written 2
               "huge-declared.h5: /level_1024/density: holds no data \\(the dataset was created but never written"
               env NEBULA_MEMORY_BUDGET_MIB=1048576 ${NEB} info ${H}/huge-declared.h5)
add_clean_test(render_declared_never_written ${H}/out-render-declared-never-written 2
               "huge-declared.toml:[0-9]+:[0-9]+: nebula\\[0\\]\\.data: .*huge-declared.h5: /level_1024/density: holds no data"
               env NEBULA_MEMORY_BUDGET_MIB=1048576 ${NEB} render ${H}/huge-declared.toml --out ${H}/out-render-declared-never-written)
add_clean_test(render_declared_over_budget ${H}/out-render-declared-over-budget 2
               "huge-declared.toml: 1 nebula\\(e\\) of 1 distinct volume\\(s\\), the largest huge-declared.h5 \\(1024\\^3\\), needs [0-9]+ MiB of memory; the budget is 4096 MiB \\(NEBULA_MEMORY_BUDGET_MIB\\)"
               env NEBULA_MEMORY_BUDGET_MIB=4096 ${NEB} render ${H}/huge-declared.toml --out ${H}/out-render-declared-over-budget)
# A metadata size HDF5 mallocs before checking it against the file's end (an object-header
# continuation of 0x8432fe295e000001 bytes, found by fuzzing): glibc's malloc returns NULL, HDF5
# fails the open, and we say so. Under ASan malloc must be allowed to return NULL as glibc's does
# (tests/fuzz/RegressionTests.cmake says why no pre-check of ours can bound it).
add_clean_test(info_hdf5_huge_metadata_size ${H}/out-info-hdf5-huge-metadata-size 2
               "h5fopen-huge-object-header.h5: cannot open as HDF5 \\(truncated or corrupt\\?\\)"
               ${NEB} info ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/nebula_file/h5fopen-huge-object-header.h5)
set_tests_properties(cli.info_hdf5_huge_metadata_size PROPERTIES
                     ENVIRONMENT_MODIFICATION
                     "ASAN_OPTIONS=string_append::allocator_may_return_null=1;LSAN_OPTIONS=string_append::fast_unwind_on_malloc=0")
# A chunk declared larger than the bytes stored for it: libhdf5 1.10.8 would copy past its own
# chunk buffer (a heap overflow found by fuzzing); refused before H5Dread, naming the chunk.
add_clean_test(info_hdf5_chunk_larger_than_stored ${H}/out-info-hdf5-chunk-larger 2
               "chunk-larger-than-its-stored-bytes.h5: /level_16/emission: the chunk at \\[0, 0, 0, 0\\] stores 8192 bytes, its 1x16x16x66 shape needs 33792"
               ${NEB} info ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/nebula_file/chunk-larger-than-its-stored-bytes.h5)
# A damaged root object header over which libhdf5 1.10.8 reads freed memory (found by fuzzing;
# tests/fuzz/asan.supp): the library still reports it bad, and the file is refused.
add_clean_test(info_hdf5_freed_object_header ${H}/out-info-hdf5-freed-header 2
               "attribute-after-freed-object-header.h5: /: missing attribute 'format_version'"
               ${NEB} info ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/nebula_file/attribute-after-freed-object-header.h5)
set_tests_properties(cli.info_hdf5_freed_object_header PROPERTIES
                     ENVIRONMENT_MODIFICATION
                     "ASAN_OPTIONS=string_append::suppressions=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/asan.supp")
add_clean_test(info_nebula_file_over_budget ${H}/out-info-nebula-file-over-budget 2
               "lit.h5: reading level 64\\^3 \\(5 volumes of one time step\\) needs [0-9]+ MiB of memory; the budget is 1 MiB \\(NEBULA_MEMORY_BUDGET_MIB\\)"
               env NEBULA_MEMORY_BUDGET_MIB=1 ${NEB} info ${P}/lit.h5)
add_clean_test(render_image_over_budget ${H}/out-render-image-over-budget 2
               "outside.toml: a 4096x4096 image needs 1024 MiB of memory; the budget is 512 MiB \\(NEBULA_MEMORY_BUDGET_MIB\\); render a smaller --size"
               env NEBULA_MEMORY_BUDGET_MIB=512 ${NEB} render ${S}/outside.toml --size 4096x4096 --out ${H}/out-render-image-over-budget)
# Under `ulimit -v` the budget is half of that limit, not of the machine's memory.
# AddressSanitizer and ThreadSanitizer reserve terabytes of shadow address space at start-up,
# which no `ulimit -v` leaves them ("ReserveShadowMemoryRange failed ... Perhaps you're using
# ulimit -v"): in their builds (tools/test-sanitize) the test is reported as skipped, with this
# reason in its output, instead of run.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[a-z,]*(address|thread)")
    add_test(NAME cli.render_image_over_ulimit
             COMMAND bash -c "echo 'skipped: a sanitizer build cannot start under ulimit -v (shadow memory)'; exit 77")
    set_tests_properties(cli.render_image_over_ulimit PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
else()
    add_clean_test(render_image_over_ulimit ${H}/out-render-image-over-ulimit 2
                   "outside.toml: a 8192x8192 image needs 4096 MiB of memory; the budget is [0-9]+ MiB \\(half of the address-space limit \\(ulimit -v\\)"
                   bash -c "ulimit -v 3000000 && exec ${NEB} render ${S}/outside.toml --size 8192x8192 --out ${H}/out-render-image-over-ulimit")
endif()
add_clean_test(render_many_nebulae_over_budget ${H}/out-render-many-nebulae-over-budget 2
               "many-nebulae.toml: 2000 nebula\\(e\\) of 2000 distinct volume\\(s\\), the largest n0 \\(64\\^3\\), needs [0-9]+ MiB of memory; the budget is 1024 MiB"
               env NEBULA_MEMORY_BUDGET_MIB=1024 ${NEB} render ${H}/many-nebulae.toml --out ${H}/out-render-many-nebulae-over-budget)
add_clean_test(render_star_catalogue_over_budget ${H}/out-render-star-catalogue-over-budget 2
               "stars_dat.toml: stars.catalog: .*stars.dat: the catalogue file needs 8 MiB of memory; the budget is 4 MiB"
               env NEBULA_MEMORY_BUDGET_MIB=4 ${NEB} render ${CMAKE_CURRENT_SOURCE_DIR}/data/scenes/cli/stars_dat.toml --out ${H}/out-render-star-catalogue-over-budget)

# 4. A FIFO (and a device) as every kind of input: refused before open, never a hang.
add_test(NAME cli.inputs_fifo COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_fifo.sh ${NEB} ${H}/fifo)
set_tests_properties(cli.inputs_fifo PROPERTIES LABELS cli TIMEOUT 240)

# 5, 11. SIGINT / SIGTERM during gen and render: exit 130 / 143 within a second, temporaries
#    removed, complete outputs kept; stale temporaries of dead processes removed by a later run.
add_test(NAME cli.interrupt_gen_render COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_interrupt.sh ${NEB} ${H}/interrupt)
set_tests_properties(cli.interrupt_gen_render PROPERTIES LABELS cli TIMEOUT 180)

# 6, 9. prep's numbers: --resolution 0 is not "the default"; a header offset near 2^64 does not
#    wrap the size check.
add_clean_test(prep_zero_resolution ${H}/out-prep-zero-resolution 2
               "--resolution: resolution must be a power of two in 16..512, got 0"
               ${NEB} prep ${P}/cloud-f32le.raw ${RAW_DIMS} --resolution 0 -o ${H}/out-prep-zero-resolution/bad.h5)
add_clean_test(prep_huge_raw_offset ${H}/out-prep-huge-raw-offset 2
               "cloud-f32le.raw: file is 30720 bytes, shorter than the header of 18446744073709548616 bytes; check --raw-offset"
               ${NEB} prep ${P}/cloud-f32le.raw ${RAW_DIMS} --raw-offset 18446744073709548616 -o ${H}/out-prep-huge-raw-offset/bad.h5)
add_clean_test(prep_raw_over_budget ${H}/out-prep-raw-over-budget 2
               "--raw-dims: a 512x512x8 volume needs 8 MiB of memory; the budget is 1 MiB \\(NEBULA_MEMORY_BUDGET_MIB\\)"
               env NEBULA_MEMORY_BUDGET_MIB=1 ${NEB} prep ${P}/cloud-f32le.raw --raw-dims 512,512,8 -o ${H}/out-prep-raw-over-budget/bad.h5)

# 7. A star CSV's bad rows are skipped with a warning naming their lines.
add_clean_test(render_star_csv_bad_rows ${H}/out-render-star-csv-bad-rows 0
               "warning: .*stars-bad-rows.csv: 10 of 12 rows skipped as bad: .*stars-bad-rows.csv:4: .*; .*stars-bad-rows.csv:5: .*; .*stars-bad-rows.csv:6: .*\\(and 7 more\\)"
               ${NEB} render ${CMAKE_CURRENT_SOURCE_DIR}/data/scenes/cli/bad_star_rows.toml --out ${H}/out-render-star-csv-bad-rows)

# 8. A nebula file with h5py's default strings (np.bytes_ null-padded, str variable-length).
add_clean_test(info_h5py_defaults ${H}/out-info-h5py-defaults 0 "creator: h5py writer$"
               ${NEB} info ${H}/h5py-defaults.h5)
add_clean_test(info_h5py_defaults_levels ${H}/out-info-h5py-defaults-levels 0 "16\\^3: density mean"
               ${NEB} info ${H}/h5py-defaults.h5)

# 10. An error inside a scene's data file names the scene file, line and key too.
add_clean_test(render_data_not_hdf5 ${H}/out-render-data-not-hdf5 2
               "not-hdf5.toml:12:1: nebula\\[0\\]\\.data: .*not-hdf5.h5: not an HDF5 file"
               ${NEB} render ${H}/not-hdf5.toml --out ${H}/out-render-data-not-hdf5)

# Two renders into one output folder: the second is refused (exit 2) while the first runs; the
# lock (flock on the folder) dies with its holder, SIGKILL included.
add_test(NAME cli.render_output_locked COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_render_lock.sh ${NEB} ${H}/lock)
set_tests_properties(cli.render_output_locked PROPERTIES LABELS cli TIMEOUT 180)
