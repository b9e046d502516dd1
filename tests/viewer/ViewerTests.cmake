# `nebula view` in a real X server (label viewer): Xvfb started by the test, real input events
# from xdotool (tests/viewer/drive_view.sh), results checked by tests/viewer/check_view.py.
# The scene is cheap (160x128, two small generated nebulae) so the window draws several frames a
# second on llvmpipe even under a loaded ctest -j.
add_test(NAME viewer.drive_under_xvfb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/drive_view.sh $<TARGET_FILE:nebula>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/two_nebulae.toml ${CMAKE_CURRENT_BINARY_DIR}/viewer/drive)
set_tests_properties(viewer.drive_under_xvfb PROPERTIES LABELS viewer TIMEOUT 240)
# The time controls on a time-evolving nebula, under Xvfb with real key events.
add_test(NAME viewer.time_controls_under_xvfb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/drive_clock.sh $<TARGET_FILE:nebula>
                 ${CMAKE_CURRENT_BINARY_DIR}/viewer/clock)
set_tests_properties(viewer.time_controls_under_xvfb PROPERTIES LABELS viewer TIMEOUT 240)
# The panel: clicks on it change the exposure as the scene file's key does.
add_test(NAME viewer.panel_under_xvfb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/drive_panel.sh $<TARGET_FILE:nebula>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/two_nebulae.toml ${CMAKE_CURRENT_BINARY_DIR}/viewer/panel)
set_tests_properties(viewer.panel_under_xvfb PROPERTIES LABELS viewer TIMEOUT 240)
# No X display: a clear message and exit 2, whatever DISPLAY the test itself runs under.
add_test(NAME viewer.no_display
         COMMAND env -u DISPLAY bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 2
                 "no X display .*use `nebula render`, or run under xvfb-run" $<TARGET_FILE:nebula>
                 view ${CMAKE_CURRENT_SOURCE_DIR}/scenes/two_nebulae.toml)
add_test(NAME viewer.help
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 0 "--record.*" $<TARGET_FILE:nebula> view --help)
add_test(NAME viewer.bad_size
         COMMAND env DISPLAY=:0 bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 2 "--size: expected WIDTHxHEIGHT"
                 $<TARGET_FILE:nebula> view ${CMAKE_CURRENT_SOURCE_DIR}/scenes/two_nebulae.toml --size huge)
set_tests_properties(viewer.no_display viewer.help viewer.bad_size PROPERTIES LABELS viewer TIMEOUT 60)
# --script: panel changes of a reflection nebula's optics and a drag, reproducibly; they change
# the image as the same keys in the scene file do, and the saved scene renders the window's frame.
add_test(NAME viewer.script_under_xvfb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/drive_script.sh $<TARGET_FILE:nebula>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/reflection.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/viewer/panel_edits.script ${CMAKE_CURRENT_BINARY_DIR}/viewer/script)
set_tests_properties(viewer.script_under_xvfb PROPERTIES LABELS viewer TIMEOUT 240)
# A bad --script is refused before the window opens, naming the file and line.
add_test(NAME viewer.bad_script
         COMMAND env DISPLAY=:0 bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh 2
                 "bad_view_script.txt:3: set nebula.dust.albedo: expected a number from 0.01 to 1, got 1.5"
                 $<TARGET_FILE:nebula> view ${CMAKE_CURRENT_SOURCE_DIR}/scenes/reflection.toml
                 --script ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_view_script.txt)
set_tests_properties(viewer.bad_script PROPERTIES LABELS viewer TIMEOUT 60)
# Min/max picking on the histogram overlay: a click moves K_max, the saved scene renders it.
add_test(NAME viewer.histogram_pick_under_xvfb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/drive_histogram.sh $<TARGET_FILE:nebula>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/reflection.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/viewer/histogram_pick.script ${CMAKE_CURRENT_BINARY_DIR}/viewer/histogram)
set_tests_properties(viewer.histogram_pick_under_xvfb PROPERTIES LABELS viewer TIMEOUT 240)
# [lod] from the panel: new thresholds and impostor size start afresh, as a render does, so the
# saved scene renders the window's frame.
add_test(NAME viewer.lod_panel_under_xvfb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/drive_round_trip.sh $<TARGET_FILE:nebula>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/lod_impostors.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/viewer/lod_panel.script ${CMAKE_CURRENT_BINARY_DIR}/viewer/lod)
set_tests_properties(viewer.lod_panel_under_xvfb PROPERTIES LABELS viewer TIMEOUT 240)
# The scene file edited while the window shows it: broken at start (the window says why), fixed
# (the scene appears), a broken edit (kept, the error in the window), a good edit (loaded from the
# same camera, as `nebula render` renders the new file).
add_test(NAME viewer.reload_under_xvfb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/drive_reload.sh $<TARGET_FILE:nebula>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/two_nebulae.toml ${CMAKE_CURRENT_BINARY_DIR}/viewer/reload)
set_tests_properties(viewer.reload_under_xvfb PROPERTIES LABELS viewer TIMEOUT 240)
# Multiple scattering switched on from the panel: solved in the background, saved, rendered.
add_test(NAME viewer.multiple_scattering_under_xvfb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/drive_round_trip.sh $<TARGET_FILE:nebula>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/reflection.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/viewer/multiple_scattering.script ${CMAKE_CURRENT_BINARY_DIR}/viewer/multiple)
set_tests_properties(viewer.multiple_scattering_under_xvfb PROPERTIES LABELS viewer TIMEOUT 240)
# The default star edited from the panel: the light swept again, the sprite moved with it.
add_test(NAME viewer.default_star_under_xvfb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/drive_round_trip.sh $<TARGET_FILE:nebula>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/default_star.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/viewer/default_star.script ${CMAKE_CURRENT_BINARY_DIR}/viewer/default_star)
set_tests_properties(viewer.default_star_under_xvfb PROPERTIES LABELS viewer TIMEOUT 240)
# --screenshot-size: a screenshot at another size than the window's, as `nebula render` draws it.
add_test(NAME viewer.screenshot_size_under_xvfb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/drive_screenshot_size.sh $<TARGET_FILE:nebula>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/two_nebulae.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/viewer/screenshot_size.script ${CMAKE_CURRENT_BINARY_DIR}/viewer/screenshot_size)
set_tests_properties(viewer.screenshot_size_under_xvfb PROPERTIES LABELS viewer TIMEOUT 240)
