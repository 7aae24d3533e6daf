# Qt Test suites run by CTest. Labels: "fast" (seconds; also run under the sanitizers in CI)
# and "slow" (minutes; CI runs them in Release).
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Test)
set(CMAKE_AUTOMOC ON)

add_library(pillar_test_common INTERFACE)
target_include_directories(pillar_test_common INTERFACE common)
target_link_libraries(pillar_test_common INTERFACE pillar_engine Qt6::Core Qt6::Test)

# pillar_add_test(<name> <label> [sources...]): tests/engine/<name>.cpp -> executable <name>.
function(pillar_add_test name label)
  add_executable(${name} engine/${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE pillar_test_common)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT 1200
    ENVIRONMENT "PILLARLAB_CLI=$<TARGET_FILE:pillarlab-cli>;QT_QPA_PLATFORM=offscreen")
endfunction()

pillar_add_test(tst_params fast)
pillar_add_test(tst_contact_analytic fast)
pillar_add_test(tst_substrate_analytic fast)
pillar_add_test(tst_energy_analytic fast)
pillar_add_test(tst_packing fast)
pillar_add_test(tst_determinism fast)
pillar_add_test(tst_sleeping fast)
pillar_add_test(tst_step_choice fast)
target_include_directories(tst_step_choice PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)  # a private class
pillar_add_test(tst_thread_split fast)
target_include_directories(tst_thread_split PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)  # a private class
pillar_add_test(tst_pair_list fast)
target_include_directories(tst_pair_list PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)  # a private class
pillar_add_test(tst_trajectory fast)
pillar_add_test(tst_protocol_result_file fast)
target_include_directories(tst_protocol_result_file PRIVATE bench)  # bench_work_precision's cache of runs
pillar_add_test(tst_watchdog fast)
pillar_add_test(tst_stability slow)
pillar_add_test(tst_cli fast)
pillar_add_test(tst_measure_affine fast)
pillar_add_test(tst_measure_stats fast)
pillar_add_test(tst_measure_profiles fast)
pillar_add_test(tst_analysis_cli fast)
pillar_add_test(tst_presets fast)
target_compile_definitions(tst_presets PRIVATE PILLAR_PRESET_DIR="${PROJECT_SOURCE_DIR}/resources/presets")
pillar_add_test(tst_packing_large slow)
pillar_add_test(tst_crash_safety slow)
target_link_libraries(tst_trajectory PRIVATE hdf5::hdf5)  # writes foreign and damaged files
add_dependencies(tst_cli pillarlab-cli)
# tst_cli reads movies back (mp4_frames.h), as a player would.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TEST_FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)
target_link_libraries(tst_cli PRIVATE PkgConfig::TEST_FFMPEG)
add_dependencies(tst_analysis_cli pillarlab-cli)
target_link_libraries(tst_analysis_cli PRIVATE hdf5::hdf5 Qt6::Gui)
add_dependencies(tst_crash_safety pillarlab-cli)

add_subdirectory(bench)

# Renderer tests (OSMesa: no display needed).
add_executable(tst_render_golden app/tst_render_golden.cpp)
target_link_libraries(tst_render_golden PRIVATE pillar_render Qt6::Test)
target_compile_definitions(tst_render_golden PRIVATE PILLAR_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
add_test(NAME tst_render_golden COMMAND tst_render_golden)
set_tests_properties(tst_render_golden PROPERTIES LABELS fast TIMEOUT 300 ENVIRONMENT "QT_QPA_PLATFORM=offscreen")

# The app's engine thread and hand-off (no display needed).
add_executable(tst_snapshot_buffer app/tst_snapshot_buffer.cpp)
target_link_libraries(tst_snapshot_buffer PRIVATE pillar_gui Qt6::Test)
add_test(NAME tst_snapshot_buffer COMMAND tst_snapshot_buffer)
add_executable(tst_sim_worker app/tst_sim_worker.cpp)
target_link_libraries(tst_sim_worker PRIVATE pillar_gui Qt6::Test)
add_test(NAME tst_sim_worker COMMAND tst_sim_worker)
add_executable(tst_work_precision_table app/tst_work_precision_table.cpp)
target_link_libraries(tst_work_precision_table PRIVATE pillar_gui Qt6::Test)
add_test(NAME tst_work_precision_table COMMAND tst_work_precision_table)
add_executable(tst_launch_options app/tst_launch_options.cpp)
target_link_libraries(tst_launch_options PRIVATE pillar_gui Qt6::Test)
add_test(NAME tst_launch_options COMMAND tst_launch_options)
set_tests_properties(tst_snapshot_buffer tst_sim_worker tst_work_precision_table tst_launch_options PROPERTIES LABELS fast TIMEOUT 600
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen")

# The real window needs an X server: run under xvfb-run (QOpenGLWidget crashes offscreen).
find_program(XVFB_RUN xvfb-run REQUIRED)
add_executable(tst_main_window app/tst_main_window.cpp)
target_link_libraries(tst_main_window PRIVATE pillar_gui Qt6::Test)
add_test(NAME tst_main_window COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:tst_main_window>)
set_tests_properties(tst_main_window PROPERTIES LABELS "fast;gui" TIMEOUT 600)
if(PILLAR_SANITIZE)
  # Mesa's DRI driver is dlopen'ed by GLX and unloaded before LeakSanitizer reports, so its
  # allocations show as "<unknown module>" and cannot be suppressed by name: leak checking is off
  # for this one test; AddressSanitizer's other checks and UBSan stay on.
  set_tests_properties(tst_main_window PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()

# `pillarlab --headless ...` is pillarlab-cli, with no display at all.
add_test(NAME headless_alias COMMAND env -u DISPLAY -u WAYLAND_DISPLAY $<TARGET_FILE:pillarlab>
  --headless pack --n 100 --seed 1 --out ${CMAKE_CURRENT_BINARY_DIR}/headless_alias_pack.h5 --overwrite --quiet)
set_tests_properties(headless_alias PROPERTIES LABELS fast TIMEOUT 120)
# Without any display the app says so and what to run instead, and --help still works.
add_test(NAME gui_without_display COMMAND env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM $<TARGET_FILE:pillarlab>)
set_tests_properties(gui_without_display PROPERTIES LABELS fast TIMEOUT 60 WILL_FAIL TRUE)
add_test(NAME gui_without_display_message COMMAND env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM $<TARGET_FILE:pillarlab>)
set_tests_properties(gui_without_display_message PROPERTIES LABELS fast TIMEOUT 60
  PASS_REGULAR_EXPRESSION "no display to open the window on.*--headless run")
add_test(NAME gui_help_without_display COMMAND env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM $<TARGET_FILE:pillarlab> --help)
set_tests_properties(gui_help_without_display PROPERTIES LABELS fast TIMEOUT 60
  PASS_REGULAR_EXPRESSION "--screenshot <FILE>.*--after-steps")
# A stale $DISPLAY (no X server there): the same kind of message, not Qt's abort.
add_test(NAME gui_with_stale_display_message COMMAND env -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM DISPLAY=:4719 $<TARGET_FILE:pillarlab>)
set_tests_properties(gui_with_stale_display_message PROPERTIES LABELS fast TIMEOUT 60
  PASS_REGULAR_EXPRESSION "DISPLAY is ':4719', but no X server answers there.*--headless run")
# `pillarlab missing.h5`: refused before a window opens, with the reader's reason.
add_test(NAME gui_missing_trajectory COMMAND ${XVFB_RUN} -a $<TARGET_FILE:pillarlab> ${CMAKE_CURRENT_BINARY_DIR}/no_such_run.h5)
set_tests_properties(gui_missing_trajectory PROPERTIES LABELS fast TIMEOUT 60
  PASS_REGULAR_EXPRESSION "pillarlab: file '.*no_such_run.h5' does not exist")
# `pillarlab --check-display` (pillarlab.sh run asks it to pick the GUI or the headless job).
add_test(NAME gui_check_display COMMAND ${XVFB_RUN} -a $<TARGET_FILE:pillarlab> --check-display)
add_test(NAME gui_check_display_stale COMMAND env -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM DISPLAY=:4719 $<TARGET_FILE:pillarlab> --check-display)
set_tests_properties(gui_check_display gui_check_display_stale PROPERTIES LABELS fast TIMEOUT 60)
set_tests_properties(gui_check_display_stale PROPERTIES WILL_FAIL TRUE)
# A display without OpenGL 3.3 (Mesa told to offer 2.1): the view says why and --screenshot
# fails at once with the reason, instead of waiting for a frame that never comes.
foreach(name gui_without_gl33 gui_without_gl33_message)
  add_test(NAME ${name} COMMAND ${XVFB_RUN} -a env MESA_GL_VERSION_OVERRIDE=2.1 $<TARGET_FILE:pillarlab>
    --n 100 --screenshot ${CMAKE_CURRENT_BINARY_DIR}/${name}.png --after-steps 10)
endforeach()
set_tests_properties(gui_without_gl33 PROPERTIES LABELS "fast;gui" TIMEOUT 120 WILL_FAIL TRUE)
set_tests_properties(gui_without_gl33_message PROPERTIES LABELS "fast;gui" TIMEOUT 120
  PASS_REGULAR_EXPRESSION "OpenGL 3.3 is not available: the display offers OpenGL 2\\.1.*no screenshot of the grains")

# The tree's own text: no history of its making, no broken links in README.md and docs/.
add_executable(tst_tree_text tree/tst_tree_text.cpp)
target_link_libraries(tst_tree_text PRIVATE Qt6::Core Qt6::Test)
target_compile_definitions(tst_tree_text PRIVATE PILLAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME tst_tree_text COMMAND tst_tree_text)
set_tests_properties(tst_tree_text PROPERTIES LABELS fast TIMEOUT 120)

# Campaigns: sweeps of runs through pillarlab-cli campaign, with real processes and SIGKILL.
pillar_add_test(tst_campaign fast)
add_dependencies(tst_campaign pillarlab-cli)
target_compile_definitions(tst_campaign PRIVATE PILLAR_CAMPAIGN_DIR="${PROJECT_SOURCE_DIR}/campaigns")
# The same on a real one-node Slurm cluster, which the test starts and stops (needs root and
# Debian's slurmctld, slurmd, slurm-client and munge; without them it says why and is skipped).
pillar_add_test(tst_campaign_slurm slow)
add_dependencies(tst_campaign_slurm pillarlab-cli)
target_compile_definitions(tst_campaign_slurm PRIVATE PILLAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_tests_properties(tst_campaign_slurm PROPERTIES LABELS "slow;slurm" TIMEOUT 900)
