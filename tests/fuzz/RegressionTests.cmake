# Included from tests/CMakeLists.txt (the normal build, any compiler): the fuzz targets' code fed
# every regression input and seed (tests/fuzz/RegressionInputsTest.cpp). Unit tier: it is quick.
file(GLOB NEBULA_FUZZ_TARGET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/Fuzz*.cpp)
add_executable(nebula_fuzz_regressions ${CMAKE_CURRENT_LIST_DIR}/RegressionInputsTest.cpp
               ${NEBULA_FUZZ_TARGET_SOURCES})
target_link_libraries(nebula_fuzz_regressions PRIVATE nebula_app GTest::gtest_main)
target_compile_definitions(nebula_fuzz_regressions PRIVATE NEBULA_FUZZ_REGRESSION
                           NEBULA_FUZZ_DIR="${CMAKE_CURRENT_LIST_DIR}")
gtest_discover_tests(nebula_fuzz_regressions TEST_PREFIX "unit.fuzz." PROPERTIES LABELS unit
                     DISCOVERY_MODE PRE_TEST TEST_FILTER "-FuzzRegressions.nebula_file")
# libhdf5 (1.10) mallocs a metadata entry's buffer at the size the file declares before checking
# it against the end of the file: regressions/nebula_file/h5fopen-huge-object-header.h5 has an
# object-header continuation of 0x8432fe295e000001 bytes, which H5C_protect asks malloc for inside
# H5Fopen. glibc's malloc returns NULL, HDF5 fails the open and our reader returns an error value;
# ASan's malloc aborts instead unless allocator_may_return_null=1 (which tools/fuzz sets for the
# fuzzers too). So this test runs with it; under ASan operator new still aborts on an impossible
# size (only malloc and friends may return NULL), so our own allocations stay checked. A pre-check
# in our reader cannot bound this soundly: every object header, heap and B-tree node HDF5 loads has
# its own declared size, and bounding them means re-implementing HDF5's metadata parsing.
# That failed load leaks 56 bytes inside HDF5 (H5C_protect's error path, H5FL_blk_malloc): the
# full unwind (libhdf5 has no frame pointers) lets tests/sanitizers/lsan.supp name H5C_protect.
add_test(NAME unit.fuzz.FuzzRegressions.nebula_file
         COMMAND nebula_fuzz_regressions --gtest_filter=FuzzRegressions.nebula_file)
set_tests_properties(unit.fuzz.FuzzRegressions.nebula_file PROPERTIES LABELS unit
                     ENVIRONMENT_MODIFICATION
                     "ASAN_OPTIONS=string_append::allocator_may_return_null=1;LSAN_OPTIONS=string_append::fast_unwind_on_malloc=0")
