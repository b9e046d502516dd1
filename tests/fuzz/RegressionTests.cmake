# Included from tests/CMakeLists.txt (the normal build, any compiler): the fuzz targets' code fed
# every regression input and seed (tests/fuzz/RegressionInputsTest.cpp). Unit tier: it is quick.
file(GLOB NEBULA_FUZZ_TARGET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/Fuzz*.cpp)
add_executable(nebula_fuzz_regressions ${CMAKE_CURRENT_LIST_DIR}/RegressionInputsTest.cpp
               ${NEBULA_FUZZ_TARGET_SOURCES})
target_link_libraries(nebula_fuzz_regressions PRIVATE nebula_app GTest::gtest_main)
target_compile_definitions(nebula_fuzz_regressions PRIVATE NEBULA_FUZZ_REGRESSION
                           NEBULA_FUZZ_DIR="${CMAKE_CURRENT_LIST_DIR}")
gtest_discover_tests(nebula_fuzz_regressions TEST_PREFIX "unit.fuzz." PROPERTIES LABELS unit
                     DISCOVERY_MODE PRE_TEST)
