# Three tiers, kept apart by name and label (Magnum's habit):
#   unit  - pure, no GL context (tests/unit)
#   gl    - needs a GL context: rendering, readback, image comparisons (tests/gl)
#   cli   - the `nebula` executable run as a user would (argument and input errors)
find_package(GTest REQUIRED)
include(GoogleTest)

set(NEBULA_TEST_DEFINES
    NEBULA_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    NEBULA_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/output)

# One unit-test executable per library, linking only that library, so a test of physics/
# cannot lean on anything above it. unit/render and unit/app: code of those libraries that needs
# no GL context (half rounding, the nebulae that dim stars; the PNG/EXR writers, and the
# scattering-table file, whose test writes an image with them); they link everything below too.
foreach(lib physics data scene render app)
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${lib}/*.cpp)
    if(sources)
        add_executable(nebula_unit_${lib} ${sources})
        target_link_libraries(nebula_unit_${lib} PRIVATE nebula_${lib} GTest::gtest_main)
        target_compile_definitions(nebula_unit_${lib} PRIVATE ${NEBULA_TEST_DEFINES})
        gtest_discover_tests(nebula_unit_${lib} TEST_PREFIX "unit.${lib}." PROPERTIES LABELS unit
                             DISCOVERY_MODE PRE_TEST)
    endif()
endforeach()
# The projection tests compare with GeographicLib's AzimuthalEquidistant (scene/Projection.h).
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
target_link_libraries(nebula_unit_scene PRIVATE ${GeographicLib_LIBRARIES})
target_include_directories(nebula_unit_scene PRIVATE ${GeographicLib_INCLUDE_DIRS})
# The nebula-file tests damage files through the HDF5 API itself.
target_link_libraries(nebula_unit_data PRIVATE ${HDF5_C_LIBRARIES})
target_include_directories(nebula_unit_data PRIVATE ${HDF5_C_INCLUDE_DIRS})

file(GLOB NEBULA_GL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gl/*.cpp)
add_executable(nebula_gl_tests ${NEBULA_GL_TEST_SOURCES})
target_link_libraries(nebula_gl_tests PRIVATE nebula_app GTest::gtest_main)
target_compile_definitions(nebula_gl_tests PRIVATE ${NEBULA_TEST_DEFINES}
                           NEBULA_EXECUTABLE="$<TARGET_FILE:nebula>")
# The end-to-end tests run the executable as a user would.
add_dependencies(nebula_gl_tests nebula)
gtest_discover_tests(nebula_gl_tests TEST_PREFIX "gl." PROPERTIES LABELS gl
                     DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

# The fuzz targets' regression inputs and seeds, through the readers (tests/fuzz).
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/RegressionTests.cmake)

# CLI tests: each line runs `nebula` and checks its exit code and a fragment of its message.
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/CliTests.cmake)

# The render farm on a real single-node Slurm cluster (label farm; tests/farm).
include(${CMAKE_CURRENT_SOURCE_DIR}/farm/FarmTests.cmake)

# `nebula view` under Xvfb with real input events (label viewer; tests/viewer).
include(${CMAKE_CURRENT_SOURCE_DIR}/viewer/ViewerTests.cmake)

# Style: every C++ file of src/ and tests/ is as the one .clang-format makes it (issue 14). A
# machine without clang-format skips it (exit 77) rather than pass it.
add_test(NAME style.clang_format
         COMMAND bash -c "command -v clang-format >/dev/null || exit 77; cd '${PROJECT_SOURCE_DIR}' && git ls-files 'src/*.cpp' 'src/*.h' 'tests/*.cpp' 'tests/*.h' 'tests/*.c' | xargs clang-format --dry-run --Werror")
set_tests_properties(style.clang_format PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 120)
