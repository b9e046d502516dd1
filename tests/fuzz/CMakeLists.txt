# libFuzzer targets, one per reader (NEBULA_FUZZ=ON, clang only; tools/fuzz builds and runs them).
# The readers' libraries are compiled with -fsanitize=fuzzer-no-link,address,undefined by the
# top-level CMakeLists, so coverage guides the fuzzer through our code.
set(NEBULA_FUZZ_TARGETS scene_toml nebula_file raw_import stars_kstars_text stars_kstars_binary
    stars_stellarium stars_csv nebula_catalog nebula_photographs scattering_exr png camera_path
    star_octree)
set(fuzz_scene_toml_SOURCES FuzzSceneToml.cpp)
set(fuzz_scene_toml_LIBS nebula_scene)
set(fuzz_nebula_file_SOURCES FuzzNebulaFile.cpp)
set(fuzz_raw_import_SOURCES FuzzRawImport.cpp)
set(fuzz_stars_kstars_text_SOURCES FuzzStarsKStarsText.cpp)
set(fuzz_stars_kstars_binary_SOURCES FuzzStarsKStarsBinary.cpp)
set(fuzz_stars_stellarium_SOURCES FuzzStarsStellarium.cpp)
set(fuzz_stars_csv_SOURCES FuzzStarsCsv.cpp)
set(fuzz_nebula_catalog_SOURCES FuzzNebulaCatalog.cpp)
set(fuzz_nebula_photographs_SOURCES FuzzNebulaPhotographs.cpp)
set(fuzz_camera_path_SOURCES FuzzCameraPath.cpp)
set(fuzz_camera_path_LIBS nebula_scene)
set(fuzz_star_octree_SOURCES FuzzStarOctree.cpp)
# The app-level image reader, compiled here from its source: linking nebula_app would build the
# whole renderer with the fuzzer's instrumentation. (The scattering-table file is in nebula_data.)
set(NEBULA_FUZZ_APP_SOURCES ${PROJECT_SOURCE_DIR}/src/app/ImageWriter.cpp)
set(fuzz_scattering_exr_SOURCES FuzzScatteringTableExr.cpp ${NEBULA_FUZZ_APP_SOURCES})
set(fuzz_scattering_exr_LIBS OpenEXR::OpenEXR ${OPENSCENEGRAPH_LIBRARIES})
set(fuzz_png_SOURCES FuzzPng.cpp ${NEBULA_FUZZ_APP_SOURCES})
set(fuzz_png_LIBS OpenEXR::OpenEXR ${OPENSCENEGRAPH_LIBRARIES})

foreach(target ${NEBULA_FUZZ_TARGETS})
    add_executable(fuzz_${target} ${fuzz_${target}_SOURCES})
    target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR}/src ${OPENSCENEGRAPH_INCLUDE_DIRS})
    target_link_libraries(fuzz_${target} PRIVATE nebula_data ${fuzz_${target}_LIBS})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
list(TRANSFORM NEBULA_FUZZ_TARGETS PREPEND fuzz_ OUTPUT_VARIABLE NEBULA_FUZZ_EXECUTABLES)
add_custom_target(fuzz_all DEPENDS ${NEBULA_FUZZ_EXECUTABLES})

# The binary seeds (tools/fuzz --seeds).
add_executable(fuzz_make_seeds MakeSeeds.cpp ${NEBULA_FUZZ_APP_SOURCES})
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/src ${OPENSCENEGRAPH_INCLUDE_DIRS})
target_link_libraries(fuzz_make_seeds PRIVATE nebula_data OpenEXR::OpenEXR ${OPENSCENEGRAPH_LIBRARIES})
