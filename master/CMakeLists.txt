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
)
target_include_directories(npr_input PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(npr_input
  PUBLIC npr_shared nlohmann_json::nlohmann_json spdlog::spdlog
  PRIVATE npr_warnings PkgConfig::HIDAPI PkgConfig::LIBLO)

add_executable(npr-input input_main.cpp)
target_link_libraries(npr-input PRIVATE npr_input CLI11::CLI11 npr_warnings)

# master: the canvas engine (a library with no GL and no network), its tools, sessions and npr-master.
add_library(npr_canvas STATIC
  canvas/batch_sampler.cpp
  canvas/buffer_stack.cpp
  canvas/canvas.cpp
  canvas/canvas_undo.cpp
  canvas/undo.cpp
  canvas/canvas_json.cpp
  canvas/document.cpp
  canvas/layer_spill.cpp
  canvas/parameter_buffer.cpp
  canvas/primitive_store.cpp
  canvas/stencil.cpp
  tools/contact_tools.cpp
  tools/create_tool.cpp
  tools/dab.cpp
  tools/source_image.cpp
  tools/tool_settings.cpp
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
  app/wall_master.cpp
  app/touch_input.cpp
  broadcast/wire_view.cpp
  broadcast/broadcaster.cpp
  journal/journal.cpp
)
target_include_directories(npr_canvas PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(npr_canvas
  PUBLIC npr_shared npr_render npr_input nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  PRIVATE npr_warnings glfw)

add_executable(npr-master main.cpp)
target_link_libraries(npr-master PRIVATE npr_canvas CLI11::CLI11 npr_warnings)

# The batch sampler's selects (?:) may only become vector blends if the compiler need not keep
# floating-point traps exact; the computed values are the same either way.
set_source_files_properties(canvas/batch_sampler.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")

add_executable(npr-wall wall_main.cpp)
target_link_libraries(npr-wall PRIVATE npr_calibration npr_shared CLI11::CLI11 nlohmann_json::nlohmann_json npr_warnings)
