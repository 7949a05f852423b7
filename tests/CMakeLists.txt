# Tests: every test carries one of the labels unit (plain, fast), gl (a headless EGL context),
# wall (real processes on loopback), cli (the programs' command lines), fuzz (corpus replays);
# house.labels checks it. `ctest --preset unit` runs the fast loop.
find_package(GTest REQUIRED)
include(GoogleTest)

# The fixtures of the tests live in tests/data/fixtures (copied from ../shared/fixtures with
# their provenance); a few calibration tests also read ../shared/fixtures itself.
get_filename_component(NPR_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

# GL tests: a headless EGL context on Mesa (llvmpipe in CI). LeakSanitizer's stop-the-world
# tracer sometimes crashes at exit among llvmpipe's threads (seen in CI), so processes that
# load Mesa run with AddressSanitizer's other checks but without leak detection; every other
# test keeps it.
set(NPR_GL_ENV "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")

# A plain unit-test binary: its sources, the libraries it links, its label and environment.
function(npr_test_binary name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS;DEFS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE NPR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ${T_DEFS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main npr_warnings)
  if(T_LABEL STREQUAL "gl")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gl ENVIRONMENT "${NPR_GL_ENV}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${T_LABEL})
  endif()
endfunction()

npr_test_binary(npr_shared_tests LABEL unit LIBS npr_shared
  SOURCES shared/ryb_test.cpp shared/primitive_table_test.cpp shared/message_test.cpp shared/delta_test.cpp
          shared/texture_test.cpp shared/buffer_image_test.cpp)

# The canvas and its tools link npr_canvas alone: no GL, no window, no devices, no sockets.
# OpenMP: tile_sampler_test.cpp compiles the samplers' lanes (omp simd loops) itself.
npr_test_binary(npr_canvas_tests LABEL unit LIBS npr_canvas Imath::Imath OpenMP::OpenMP_CXX
  SOURCES master/canvas/step_test.cpp master/canvas/dirty_tiles_test.cpp master/canvas/layer_test.cpp master/canvas/document_test.cpp
          master/canvas/parameter_buffer_test.cpp master/canvas/line_test.cpp master/canvas/tile_sampler_test.cpp master/canvas/half_test.cpp master/canvas/thread_split_test.cpp master/canvas/texture_library_test.cpp master/canvas/texture_folder_test.cpp master/tools/tools_test.cpp
          master/tools/source_image_test.cpp master/tools/image_guides_test.cpp master/tools/process_tools_test.cpp
          master/tools/direct_mode_test.cpp)

# The rest of the master (undo and replication are checked against a render node's replica).
npr_test_binary(npr_master_tests LABEL unit LIBS npr_master npr_node
  SOURCES master/canvas/undo_test.cpp master/interface/interface_test.cpp master/session/session_test.cpp
          master/broadcast/replication_test.cpp master/broadcast/line_replication_test.cpp master/journal/journal_test.cpp master/app/master_config_test.cpp)

# The status page's server, token, bodies, board and metrics (tests named operator.*).
add_executable(npr_operator_tests master/operator/operator_test.cpp)
target_compile_definitions(npr_operator_tests PRIVATE NPR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(npr_operator_tests PRIVATE npr_operator PkgConfig::HTTPLIB GTest::gtest_main npr_warnings)
gtest_discover_tests(npr_operator_tests TEST_PREFIX operator. DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit TIMEOUT 120)

npr_test_binary(npr_node_tests LABEL unit LIBS npr_node npr_canvas SOURCES render_node/tile_calibration_test.cpp render_node/node_parts_test.cpp)
# The node's parts on a real renderer (headless EGL).
npr_test_binary(npr_node_gl_tests LABEL gl LIBS npr_node npr_canvas SOURCES render_node/texture_cache_test.cpp)

# npr-wall's supervision links npr_supervisor alone (test_util.h needs the canvas's header only).
npr_test_binary(npr_supervisor_tests LABEL unit LIBS npr_supervisor npr_canvas SOURCES master/supervisor/supervisor_test.cpp)
# Network namespaces, veth pairs, a bridge and tc: real ones (the tests run as root).
npr_test_binary(npr_netns_tests LABEL wall LIBS npr_supervisor SOURCES master/supervisor/netns_test.cpp)

# Touch input: descriptors and recordings of real digitizers (tests/data/fixtures/hid), TUIO.
add_executable(npr_input_tests input/hid_fixtures_test.cpp input/hid_parser_test.cpp input/tuio_test.cpp input/input_config_test.cpp
  input/touch_points_test.cpp)
target_include_directories(npr_input_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(npr_input_tests PRIVATE NPR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(npr_input_tests PRIVATE npr_input GTest::gtest_main npr_warnings PkgConfig::LIBLO)
gtest_discover_tests(npr_input_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Calibration: maps, homographies, MPCDI (real files from other tools in ../shared/fixtures).
add_executable(npr_calibration_tests calibration/blend_test.cpp calibration/homography_test.cpp calibration/mpcdi_test.cpp
  calibration/structured_light_test.cpp)
target_include_directories(npr_calibration_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(npr_calibration_tests PRIVATE
  NPR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" NPR_SHARED_DIR="${NPR_SHARED_DIR}" NPR_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")
# simulated_camera.h photographs in parallel (OpenMP).
target_link_libraries(npr_calibration_tests PRIVATE npr_calibration GTest::gtest_main npr_warnings nlohmann_json::nlohmann_json
                      OpenMP::OpenMP_CXX)
gtest_discover_tests(npr_calibration_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The calibration pass and the seams on a simulated table (GL).
add_executable(npr_calibration_gl_tests calibration/seam_test.cpp)
target_include_directories(npr_calibration_gl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(npr_calibration_gl_tests PRIVATE NPR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(npr_calibration_gl_tests PRIVATE npr_calibration npr_node npr_master npr_render GTest::gtest_main npr_warnings)
gtest_discover_tests(npr_calibration_gl_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gl ENVIRONMENT "${NPR_GL_ENV}")

add_executable(npr_gl_tests render/renderer_test.cpp render/golden_test.cpp render/tile_exact_test.cpp
  render/line_render_test.cpp)
target_include_directories(npr_gl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(npr_gl_tests PRIVATE NPR_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
                           NPR_GOLDEN_OUT="${CMAKE_CURRENT_BINARY_DIR}/golden-out")
target_link_libraries(npr_gl_tests PRIVATE npr_render GTest::gtest_main npr_warnings)
gtest_discover_tests(npr_gl_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gl ENVIRONMENT "${NPR_GL_ENV}")

# The master's GL side: exports at any size, the interface's golden images.
add_executable(npr_master_gl_tests master/app/export_test.cpp master/interface/interface_golden_test.cpp master/app/timelapse_test.cpp
  master/app/lines_golden_test.cpp master/app/buffer_view_golden_test.cpp)
target_include_directories(npr_master_gl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(npr_master_gl_tests PRIVATE NPR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" NPR_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}"
                           NPR_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden" NPR_GOLDEN_OUT="${CMAKE_CURRENT_BINARY_DIR}/golden-out")
target_link_libraries(npr_master_gl_tests PRIVATE npr_master GTest::gtest_main npr_warnings)
gtest_discover_tests(npr_master_gl_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gl ENVIRONMENT "${NPR_GL_ENV}")

# Fuzz targets: linked with libFuzzer in the fuzz preset, replaying their corpus otherwise.
foreach(target primitive_table line_table texture parameter_buffer session document message delta snapshot topic journal wall_config mpcdi_xml pfm mpcdi
               hid_descriptor hid_recording tuio overlay operator_messages operator_body texture_messages
               buffer_image)
  add_executable(fuzz_${target} fuzz/fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE npr_master npr_calibration npr_input npr_warnings)
  if(NPR_FUZZ)
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(fuzz_${target} PRIVATE fuzz/replay_main.cpp)
    add_test(NAME fuzz_corpus.${target}
             COMMAND fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${target})
    set_tests_properties(fuzz_corpus.${target} PROPERTIES LABELS fuzz)
  endif()
endforeach()

# npr-master's command line: contracts other tools rely on.
set(out ${CMAKE_CURRENT_BINARY_DIR}/cli)
add_test(NAME cli.headless_session
         COMMAND ${CMAKE_COMMAND} -DMASTER=$<TARGET_FILE:npr-master>
                 -DSESSION=${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_session.json -DOUT=${out}/headless
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/headless_session.cmake)
set_tests_properties(cli.headless_session PROPERTIES LABELS cli ENVIRONMENT "${NPR_GL_ENV}")
add_test(NAME cli.show_buffer
         COMMAND ${CMAKE_COMMAND} -DMASTER=$<TARGET_FILE:npr-master>
                 -DSESSION=${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_session.json -DOUT=${out}/show-buffer
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/show_buffer.cmake)
set_tests_properties(cli.show_buffer PROPERTIES LABELS cli ENVIRONMENT "${NPR_GL_ENV}")
add_test(NAME cli.missing_session COMMAND npr-master --session ${out}/does-not-exist.json --headless)
set_tests_properties(cli.missing_session PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.missing_session_message COMMAND npr-master --session ${out}/does-not-exist.json --headless)
set_tests_properties(cli.missing_session_message PROPERTIES PASS_REGULAR_EXPRESSION "does-not-exist.json")
add_test(NAME cli.bad_session
         COMMAND npr-master --session ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/session/wrong_types.json --headless)
set_tests_properties(cli.bad_session PROPERTIES PASS_REGULAR_EXPRESSION "wrong_types.json: [0-9]+ problem")
add_test(NAME cli.bad_session_exit
         COMMAND npr-master --session ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/session/wrong_types.json --headless)
set_tests_properties(cli.bad_session_exit PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.help COMMAND npr-master --help)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "--stats-json")
add_test(NAME cli.document_export
         COMMAND ${CMAKE_COMMAND} -DMASTER=$<TARGET_FILE:npr-master> -DSESSION=${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_session.json
                 -DOUT=${out}/export -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/document_export.cmake)
set_tests_properties(cli.document_export PROPERTIES LABELS cli ENVIRONMENT "${NPR_GL_ENV}")
set_tests_properties(cli.headless_session cli.missing_session cli.missing_session_message cli.bad_session
                     cli.bad_session_exit cli.help PROPERTIES LABELS cli)

# A missing user texture is named in the log and the rest keeps working (headless: no DISPLAY).
add_test(NAME cli.desktop_bad_texture
         COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
                 $<TARGET_FILE:npr-master> --config ${CMAKE_CURRENT_SOURCE_DIR}/data/desktop_bad_texture.json
                 --frames 2 --render ${out}/bad_texture.png)
set_tests_properties(cli.desktop_bad_texture PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "no-such-brush.png.*the other textures are loaded" ENVIRONMENT "${NPR_GL_ENV}")
add_test(NAME cli.desktop_bad_config
         COMMAND $<TARGET_FILE:npr-master> --config ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/session/wrong_types.json)
set_tests_properties(cli.desktop_bad_config PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION "wrong_types.json: not an npr config")

add_test(NAME cli.desktop_dump
         COMMAND ${CMAKE_COMMAND} -DMASTER=$<TARGET_FILE:npr-master>
                 -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/data/desktop_bad_texture.json -DOUT=${out}/dump
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/desktop_dump.cmake)
set_tests_properties(cli.desktop_dump PROPERTIES LABELS cli ENVIRONMENT "${NPR_GL_ENV}")

# A real window under Xvfb, driven by xdotool (both installed by scripts/setup).
add_test(NAME gui.desktop_xvfb
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/desktop_xvfb.sh $<TARGET_FILE:npr-master>
                 ${PROJECT_SOURCE_DIR}/configs/desktop.json ${CMAKE_CURRENT_BINARY_DIR}/gui)
set_tests_properties(gui.desktop_xvfb PROPERTIES LABELS "cli;gui" TIMEOUT 300 ENVIRONMENT "${NPR_GL_ENV}")
# Tile windows of a simulated wall: the mouse in one is forwarded by its node to the master.
add_test(NAME gui.wall_windows_xvfb
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/wall_windows_xvfb.sh $<TARGET_FILE:npr-wall>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/wall_windows.json ${CMAKE_CURRENT_SOURCE_DIR}/data/touch_session.json
                 ${CMAKE_CURRENT_BINARY_DIR}/gui-wall)
set_tests_properties(gui.wall_windows_xvfb PROPERTIES LABELS "cli;gui" TIMEOUT 300 RUN_SERIAL TRUE ENVIRONMENT "${NPR_GL_ENV}")

# wall.swapSync in a real window: Mesa's GLX has no swap groups, so "hardware" is refused
# with the reason and "auto" falls back to the software barrier.
add_test(NAME gui.swap_sync_xvfb
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/swap_sync_xvfb.sh $<TARGET_FILE:npr-render-node>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/wall_windows.json ${CMAKE_CURRENT_BINARY_DIR}/gui-swap-sync)
set_tests_properties(gui.swap_sync_xvfb PROPERTIES LABELS "cli;gui" TIMEOUT 120 ENVIRONMENT "${NPR_GL_ENV}")

if(NPR_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The camera of the capture wall test.
# Only the sources it needs (no OpenImageIO to load: it starts once per picture).
add_executable(npr_test_camera calibration/camera_main.cpp ${PROJECT_SOURCE_DIR}/calibration/pfm.cpp
  ${PROJECT_SOURCE_DIR}/calibration/homography.cpp ${PROJECT_SOURCE_DIR}/calibration/zip_archive.cpp)
target_include_directories(npr_test_camera PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/calibration ${PROJECT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/shared)
target_link_libraries(npr_test_camera PRIVATE glm::glm PkgConfig::LIBZIP OpenMP::OpenMP_CXX CLI11::CLI11 npr_warnings)

# The wall end to end: real npr-master, npr-render-node and npr-wall processes on loopback.
add_executable(npr_wall_tests wall/wall_test.cpp wall/texture_wall_test.cpp wall/buffer_wall_test.cpp wall/capture_test.cpp wall/touch_test.cpp wall/netns_wall_test.cpp
  wall/wall_harness.cpp)
target_include_directories(npr_wall_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(npr_wall_tests PRIVATE
  NPR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" NPR_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/wall"
  NPR_MASTER_BIN="$<TARGET_FILE:npr-master>" NPR_NODE_BIN="$<TARGET_FILE:npr-render-node>" NPR_WALL_BIN="$<TARGET_FILE:npr-wall>"
  NPR_CALIBRATE_BIN="$<TARGET_FILE:npr-calibrate>" NPR_CAMERA_BIN="$<TARGET_FILE:npr_test_camera>")
target_include_directories(npr_wall_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/calibration)
target_link_libraries(npr_wall_tests PRIVATE npr_shared npr_calibration npr_master cppzmq nlohmann_json::nlohmann_json GTest::gtest_main npr_warnings
                      OpenMP::OpenMP_CXX)
add_dependencies(npr_wall_tests npr-master npr-render-node npr-wall npr-calibrate npr_test_camera)
gtest_discover_tests(npr_wall_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS wall ENVIRONMENT "${NPR_GL_ENV}" RUN_SERIAL TRUE TIMEOUT 900)

# The status page on a real wall master (tests named operator.*; the browser's side below).
add_executable(npr_operator_wall_tests wall/operator_wall_test.cpp wall/wall_harness.cpp)
target_include_directories(npr_operator_wall_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(npr_operator_wall_tests PRIVATE
  NPR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" NPR_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/wall"
  NPR_MASTER_BIN="$<TARGET_FILE:npr-master>" NPR_NODE_BIN="$<TARGET_FILE:npr-render-node>" NPR_WALL_BIN="$<TARGET_FILE:npr-wall>")
target_link_libraries(npr_operator_wall_tests PRIVATE npr_shared nlohmann_json::nlohmann_json PkgConfig::HTTPLIB GTest::gtest_main npr_warnings)
add_dependencies(npr_operator_wall_tests npr-master npr-render-node npr-wall)
gtest_discover_tests(npr_operator_wall_tests TEST_PREFIX operator. DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS wall ENVIRONMENT "${NPR_GL_ENV}" RUN_SERIAL TRUE TIMEOUT 600)

# The Debian package of this build: made by CPack, checked, installed with apt-get, run from
# the installed files, purged (as root; only the package checks otherwise).
add_test(NAME operator.package_install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/install_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(operator.package_install PROPERTIES LABELS wall RUN_SERIAL TRUE TIMEOUT 900 ENVIRONMENT "${NPR_GL_ENV}")

# The status page in headless chromium (puppeteer-core) against a real npr-wall of four nodes.
add_test(NAME operator.browser
         COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/operator/browser_test.mjs --build ${CMAKE_BINARY_DIR}
                 --source ${PROJECT_SOURCE_DIR} --out ${CMAKE_CURRENT_BINARY_DIR}/operator-browser)
set_tests_properties(operator.browser PROPERTIES LABELS wall RUN_SERIAL TRUE TIMEOUT 600 ENVIRONMENT "${NPR_GL_ENV}")

# A wall config is validated whole: every problem at once, the file named.
add_test(NAME cli.bad_wall_config COMMAND npr-master --config ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_wall.json --check)
set_tests_properties(cli.bad_wall_config PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "bad_wall.json: 5 problem.*must differ.*rate must be a number in 1..240.*not inside the 100x100 canvas.*used by another tile.*rect must be")
add_test(NAME cli.bad_wall_config_exit COMMAND npr-master --config ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_wall.json --check)
set_tests_properties(cli.bad_wall_config_exit PROPERTIES LABELS cli WILL_FAIL TRUE)
add_test(NAME cli.bad_interface_config COMMAND npr-master --config ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_interface.json --check)
set_tests_properties(cli.bad_interface_config PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "bad_interface.json: 6 problem.*memory is not a setting.*levels must be an integer.*ownership.*must be .nearest. or .last.*scale.*0.25..8.*user.*must be a user slot.*off the 1600x1200 canvas")
# One config, read once: every section's problems (unknown keys too) in one list, in the
# order of the sections.
add_test(NAME cli.bad_config_every_section COMMAND npr-master --config ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_sections.json --check)
set_tests_properties(cli.bad_config_every_section PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "bad_sections.json: 8 problem.*windw is not a setting.*window.widht is not a setting.*undo.levels must be.*interface.palettes.0.: unknown key .colour.*wall.swapSync must be .auto., .software. or .hardware.*wall.tiles.0..outptu is not a setting.*wall.tiles.1..rect .400, 0, 500, 600. is not inside.*input.sources.0..prot is not a setting")
add_test(NAME cli.timelapse_not_a_journal COMMAND npr-master --timelapse ${CMAKE_CURRENT_SOURCE_DIR}/data --out ${CMAKE_CURRENT_BINARY_DIR}/timelapse-none)
set_tests_properties(cli.timelapse_not_a_journal PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION "data: holds no complete journal checkpoint")
add_test(NAME cli.wall_configs_valid COMMAND npr-master --config ${PROJECT_SOURCE_DIR}/configs/small-2x2.json --check)
set_tests_properties(cli.wall_configs_valid PROPERTIES LABELS cli)
add_test(NAME cli.render_node_help COMMAND npr-render-node --help)
set_tests_properties(cli.render_node_help PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION "--tile.*--master.*--headless.*--dump")
add_test(NAME cli.wall_help COMMAND npr-wall --help)
set_tests_properties(cli.wall_help PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION "--config.*--headless.*--session.*--frames.*--out")
add_test(NAME cli.render_node_unknown_tile COMMAND npr-render-node --config ${PROJECT_SOURCE_DIR}/configs/small-2x2.json --tile 9 --headless)
set_tests_properties(cli.render_node_unknown_tile PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION "small-2x2.json: has no tile 9 \\(its tiles: 0, 1, 2, 3\\)"
  ENVIRONMENT "${NPR_GL_ENV}")

# npr-input: the JSON it prints is a contract (docs/INPUT.md).
set(hid ${CMAKE_CURRENT_SOURCE_DIR}/data/fixtures/hid)
add_test(NAME cli.input_help COMMAND npr-input dump --help)
set_tests_properties(cli.input_help PROPERTIES PASS_REGULAR_EXPRESSION "--hid-descriptor.*--hid-replay.*--hid-device.*--tuio")
add_test(NAME cli.input_descriptor COMMAND npr-input dump --hid-descriptor ${hid}/egalax_0eef_790a.txt)
set_tests_properties(cli.input_descriptor PROPERTIES
  PASS_REGULAR_EXPRESSION "\"touch\": {.*\"application\": \"Touch Screen\".*\"contactsPerReport\": 5.*\"scanTime\": {")
add_test(NAME cli.input_replay COMMAND npr-input dump --hid-replay ${hid}/3m_0596_0506.synthetic.hid --fast)
set_tests_properties(cli.input_replay PROPERTIES PASS_REGULAR_EXPRESSION
  "{\"t\":0.008,\"contacts\":\\[{\"id\":1,\"x\":8191,\"y\":8191,\"nx\":0.249977,\"ny\":0.249977,\"state\":\"down\",\"confidence\":1,\"pressure\":null")
add_test(NAME cli.input_bad_descriptor COMMAND npr-input dump --hid-descriptor ${hid}/README.md)
set_tests_properties(cli.input_bad_descriptor PROPERTIES PASS_REGULAR_EXPRESSION "README.md: report descriptor byte [0-9]+: ")
add_test(NAME cli.input_bad_descriptor_exit COMMAND npr-input dump --hid-descriptor ${hid}/README.md)
set_tests_properties(cli.input_bad_descriptor_exit PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.input_no_device COMMAND npr-input dump --hid-device dead:beef)
set_tests_properties(cli.input_no_device PROPERTIES PASS_REGULAR_EXPRESSION "dead:beef: no touch screen or touch pad with this id is connected")
add_test(NAME cli.input_list COMMAND npr-input list)
add_test(NAME cli.input_points
         COMMAND ${CMAKE_COMMAND} -DINPUT=$<TARGET_FILE:npr-input> -DCALIBRATE=$<TARGET_FILE:npr-calibrate> -DMASTER=$<TARGET_FILE:npr-master>
                 -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/data/wall_2x2.json -DREPLAY=${CMAKE_CURRENT_SOURCE_DIR}/data/touch_targets.elo.hid
                 -DOUT=${out}/points -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/input_points.cmake)
set_tests_properties(cli.input_help cli.input_descriptor cli.input_replay cli.input_bad_descriptor cli.input_bad_descriptor_exit
                     cli.input_no_device cli.input_list cli.input_points PROPERTIES LABELS cli)

# npr-calibrate and the render node's patterns.
set(fixtures ${CMAKE_CURRENT_SOURCE_DIR}/data/fixtures/calibration)
add_test(NAME cli.calibrate_help COMMAND npr-calibrate --help)
set_tests_properties(cli.calibrate_help PROPERTIES PASS_REGULAR_EXPRESSION "inspect.*export.*import.*capture.*touch.*patterns.*preview")
add_test(NAME cli.calibrate_inspect_synthetic COMMAND npr-calibrate inspect --strict ${fixtures}/synthetic_2x2_tabletop.mpcdi)
set_tests_properties(cli.calibrate_inspect_synthetic PROPERTIES
  PASS_REGULAR_EXPRESSION "\"profile\": \"2d\".*\"id\": \"proj_r0c0\".*\"xSize\": 0.5714286.*\"resolution\": \\[[ \n]*1600,[ \n]*1200[ \n]*\\].*\"grid\": \\[[ \n]*17,[ \n]*13.*\"bitDepth\": 8.*\"bitDepth\": 16.*\"conformant\": true")
add_test(NAME cli.calibrate_inspect_sgct COMMAND npr-calibrate inspect --pfm-top-first ${fixtures}/sgct_correction_mesh.mpcdi)
set_tests_properties(cli.calibrate_inspect_sgct PROPERTIES
  PASS_REGULAR_EXPRESSION "\"profile\": \"3d\".*\"xmlMember\": \"mpcdi1_.xml\".*\"grid\": \\[[ \n]*32,[ \n]*32.*\"values\": \"offset\".*\"alpha\": null.*\"conformant\": false.*TBD")
add_test(NAME cli.calibrate_inspect_sgct_strict COMMAND npr-calibrate inspect --strict ${fixtures}/sgct_correction_mesh.mpcdi)
set_tests_properties(cli.calibrate_inspect_sgct_strict PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.calibrate_inspect_not_mpcdi COMMAND npr-calibrate inspect ${fixtures}/tide_configuration_2x2.json)
set_tests_properties(cli.calibrate_inspect_not_mpcdi PROPERTIES PASS_REGULAR_EXPRESSION "tide_configuration_2x2.json: not a zip archive")
add_test(NAME cli.calibrate_import
         COMMAND ${CMAKE_COMMAND} -DCALIBRATE=$<TARGET_FILE:npr-calibrate> -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/data/wall_fixture_table.json
                 -DGOOD=${fixtures}/synthetic_2x2_tabletop.mpcdi -DBAD=${fixtures}/sgct_correction_mesh.mpcdi -DOUT=${out}/import
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/calibrate_import.cmake)
add_test(NAME cli.calibrate_touch
         COMMAND ${CMAKE_COMMAND} -DCALIBRATE=$<TARGET_FILE:npr-calibrate> -DMASTER=$<TARGET_FILE:npr-master>
                 -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/data/wall_fixture_table.json -DPOINTS=${CMAKE_CURRENT_SOURCE_DIR}/data/touch_points.json -DOUT=${out}/touch
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/calibrate_touch.cmake)
add_test(NAME cli.calibrate_preview COMMAND npr-calibrate preview --config ${PROJECT_SOURCE_DIR}/configs/small-2x2.json --out ${out}/preview --step 4)
set_tests_properties(cli.calibrate_preview PROPERTIES PASS_REGULAR_EXPRESSION "simulated white: worst deviation 0\\.[0-9]+% from the target")
add_test(NAME cli.render_node_pattern
         COMMAND ${CMAKE_COMMAND} -DNODE=$<TARGET_FILE:npr-render-node> -DCONFIG=${PROJECT_SOURCE_DIR}/configs/small-2x2.json -DOUT=${out}/pattern
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/render_node_pattern.cmake)
set_tests_properties(cli.render_node_pattern PROPERTIES ENVIRONMENT "${NPR_GL_ENV}")
set_tests_properties(cli.calibrate_help cli.calibrate_inspect_synthetic cli.calibrate_inspect_sgct cli.calibrate_inspect_sgct_strict
                     cli.calibrate_inspect_not_mpcdi cli.calibrate_import cli.calibrate_touch cli.calibrate_preview cli.render_node_pattern
                     PROPERTIES LABELS cli)

# House rules the repository checks itself (scripts/house runs the same checks and lists the
# longest functions and files).
add_test(NAME house.labels COMMAND ${CMAKE_COMMAND} -DCTEST=${CMAKE_CTEST_COMMAND} -DBUILD=${PROJECT_BINARY_DIR}
                                   -P ${CMAKE_CURRENT_SOURCE_DIR}/house/every_test_labelled.cmake)
set_tests_properties(house.labels PROPERTIES LABELS unit)

# House rules (scripts/house; `scripts/house` alone also lists the longest functions and files).
# house.format needs clang-format (scripts/setup installs it; exit 2 without it).
find_program(NPR_PYTHON3 python3 REQUIRED)
set(NPR_HOUSE ${NPR_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/house)
add_test(NAME house.gl_only_in_shared_render COMMAND ${NPR_HOUSE} gl --root ${PROJECT_SOURCE_DIR})
add_test(NAME house.format COMMAND ${NPR_HOUSE} format --root ${PROJECT_SOURCE_DIR})
add_test(NAME house.functions COMMAND ${NPR_HOUSE} functions --root ${PROJECT_SOURCE_DIR})
add_test(NAME house.files COMMAND ${NPR_HOUSE} files --root ${PROJECT_SOURCE_DIR})
add_test(NAME house.selftest COMMAND ${NPR_HOUSE} selftest)
add_test(NAME house.gl_check_catches_planted_call
         COMMAND ${CMAKE_COMMAND} -DPYTHON=${NPR_PYTHON3} -DHOUSE=${PROJECT_SOURCE_DIR}/scripts/house
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/house-planted
                 -P ${PROJECT_SOURCE_DIR}/tests/house/planted_gl_call.cmake)
set_tests_properties(house.gl_only_in_shared_render house.format house.functions house.files house.selftest
                     house.gl_check_catches_planted_call PROPERTIES LABELS unit)

# A wall master without wall.operator.tokenFile writes the status page's token into
# $XDG_CONFIG_HOME/npr-wall: for the tests that run one on a config of configs/, the build tree.
get_property(npr_plain_tests DIRECTORY PROPERTY TESTS)
set_property(TEST ${npr_plain_tests} APPEND PROPERTY ENVIRONMENT "XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/config-home")
