# master/input: touch sources (HID digitizers through hidapi, recordings, TUIO through liblo)
# as touch frames; no canvas, no GL.
add_library(npr_input STATIC
  input/hid_descriptor.cpp
  input/hid_touch.cpp
  input/hid_frames.cpp
  input/hid_replay.cpp
  input/hid_device.cpp
  input/hid_source.cpp
  input/touch_frame.cpp
  input/tuio.cpp
  input/input_config.cpp
  input/input_hub.cpp
  input/touch_points.cpp
  input/input_tool.cpp
)
target_include_directories(npr_input PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(npr_input
  PUBLIC npr_shared nlohmann_json::nlohmann_json spdlog::spdlog
  PRIVATE npr_warnings PkgConfig::HIDAPI PkgConfig::LIBLO)

add_executable(npr-input input_main.cpp)
target_link_libraries(npr-input PRIVATE npr_input CLI11::CLI11 npr_warnings)

# npr_canvas: the canvas and its tools only (buffers, layers, primitives, the step, documents,
# undo; dabs and creation). No GL, no window, no devices, no sockets: its tests link nothing else.
add_library(npr_canvas STATIC
  canvas/batch_sampler.cpp
  canvas/scattered_sampler.cpp
  canvas/buffer_stack.cpp
  canvas/half.cpp
  canvas/canvas.cpp
  canvas/canvas_step.cpp
  canvas/thread_split.cpp
  canvas/canvas_undo.cpp
  canvas/canvas_lines.cpp
  canvas/line_store.cpp
  canvas/undo.cpp
  canvas/canvas_json.cpp
  canvas/document.cpp
  canvas/layer_spill.cpp
  canvas/parameter_buffer.cpp
  canvas/primitive_store.cpp
  canvas/stencil.cpp
  canvas/texture_library.cpp
  canvas/texture_folder.cpp
  canvas/buffer_view.cpp
  tools/contact_tools.cpp
  tools/create_tool.cpp
  tools/dab.cpp
  tools/source_image.cpp
  tools/image_guides.cpp
  tools/tool_settings.cpp
)
target_include_directories(npr_canvas PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(npr_canvas
  PUBLIC npr_shared nlohmann_json::nlohmann_json
  PRIVATE npr_warnings OpenMP::OpenMP_CXX)

# npr_operator: the status page's HTTP server (cpp-httplib), its API and token, the board the
# frame loop takes requests from, and the log ring. No canvas: its tests and fuzz target link it alone.
add_library(npr_operator STATIC
  operator/log_ring.cpp
  operator/operator_api.cpp
  operator/operator_board.cpp
  operator/operator_server.cpp
  operator/operator_token.cpp
)
target_include_directories(npr_operator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(npr_operator PRIVATE NPR_WEB_SOURCE_DIR="${PROJECT_SOURCE_DIR}/web/operator")
target_link_libraries(npr_operator
  PUBLIC npr_shared nlohmann_json::nlohmann_json spdlog::spdlog
  PRIVATE npr_warnings PkgConfig::HTTPLIB)

# npr_master: everything around the canvas that makes the master: the interface (palettes,
# menus), scripted sessions, the broadcast to the wall, the journal, and the programs' logic (app/).
add_library(npr_master STATIC
  interface/pie_menu.cpp
  interface/palette.cpp
  interface/interface.cpp
  interface/interface_json.cpp
  interface/interface_overlay.cpp
  session/session.cpp
  session/session_runner.cpp
  app/headless.cpp
  app/run_stats.cpp
  app/render_canvas.cpp
  app/export.cpp
  app/timelapse.cpp
  app/canvas_mirror.cpp
  app/desktop.cpp
  app/desktop_config.cpp
  app/master_config.cpp
  app/wall_master.cpp
  app/wall_operator.cpp
  app/wall_operator_status.cpp
  app/master_view.cpp
  app/master_program.cpp
  app/touch_input.cpp
  broadcast/region_router.cpp
  broadcast/wire_view.cpp
  broadcast/broadcaster.cpp
  broadcast/broadcaster_status.cpp
  broadcast/broadcaster_buffers.cpp
  broadcast/broadcaster_textures.cpp
  journal/journal.cpp
)
target_include_directories(npr_master PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(npr_master PRIVATE NPR_VERSION="${PROJECT_VERSION}")
target_link_libraries(npr_master
  PUBLIC npr_canvas npr_render npr_input npr_operator nlohmann_json::nlohmann_json
  PRIVATE npr_warnings glfw)

add_executable(npr-master main.cpp)
target_link_libraries(npr-master PRIVATE npr_master CLI11::CLI11 npr_warnings)

# The batch samplers' selects (?:) may only become vector blends if the compiler need not keep
# floating-point traps exact; the computed values are the same either way. Its helpers pass
# vectors only inside always-inlined code, so the psABI note on them never applies.
set_source_files_properties(canvas/batch_sampler.cpp canvas/scattered_sampler.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-Wno-psabi")

# npr_supervisor: npr-wall's work, the wall's processes on one machine (start, restart, stop
# deadlines) and wall.png from the tiles' last frames. No canvas and no GL of its own.
add_library(npr_supervisor STATIC
  supervisor/supervisor.cpp
  supervisor/wall_picture.cpp
  supervisor/wall_run.cpp
  supervisor/netns.cpp
)
target_include_directories(npr_supervisor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(npr_supervisor PUBLIC npr_shared npr_calibration PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog npr_warnings)

add_executable(npr-wall wall_main.cpp)
target_link_libraries(npr-wall PRIVATE npr_supervisor CLI11::CLI11 npr_warnings)
