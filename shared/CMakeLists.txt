# npr_shared: what master, render nodes and calibration all need. Depends on system libraries only.
add_library(npr_shared STATIC
  color/ryb.cpp
  core/hash.cpp
  image/builtin_textures.cpp
  image/image_io.cpp
  image/texture.cpp
  image/text_atlas.cpp
  primitives/line.cpp
  primitives/line_table.cpp
  primitives/primitive.cpp
  primitives/primitive_table.cpp
  protocol/delta.cpp
  protocol/line_wire.cpp
  protocol/message.cpp
  protocol/operator_messages.cpp
  protocol/texture_messages.cpp
  protocol/buffer_image.cpp
  protocol/overlay.cpp
  protocol/regions.cpp
  protocol/snapshot.cpp
  transport/transport.cpp
  wall/wall_config.cpp
)
target_include_directories(npr_shared PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# shared/render: the only room that calls gl*. Backends: headless EGL and a GLFW window.
add_library(npr_render STATIC
  render/canvas_window.cpp
  render/fill_rate_probe.cpp
  render/glfw_window.cpp
  render/gl_program.cpp
  render/gpu_layer.cpp
  render/gpu_lines.cpp
  render/headless_egl.cpp
  render/overlay_renderer.cpp
  render/pattern_renderer.cpp
  render/primitive_layout.cpp
  render/renderer.cpp
  render/swap_group.cpp
  render/warp_blend_pass.cpp
)
target_include_directories(npr_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(npr_render PUBLIC npr_shared PRIVATE npr_warnings PkgConfig::EPOXY glfw nlohmann_json::nlohmann_json)
target_link_libraries(npr_shared
  PUBLIC glm::glm spdlog::spdlog
  PRIVATE npr_warnings OpenImageIO::OpenImageIO PkgConfig::XXHASH PkgConfig::ZSTD cppzmq nlohmann_json::nlohmann_json)
