# render_node: the node's parts (channel, replica mirror, calibration pass, swap sync, patterns,
# pointer, frame output), the loop that wires them, and npr-render-node. Depends on shared and calibration.
add_library(npr_node STATIC
  buffer_pictures.cpp
  frame_output.cpp
  master_channel.cpp
  node.cpp
  node_setup.cpp
  pattern_mode.cpp
  pointer_forwarding.cpp
  replica.cpp
  replica_records.cpp
  replica_lines.cpp
  replica_mirror.cpp
  replica_sync.cpp
  swap_sync.cpp
  test_hooks.cpp
  texture_cache.cpp
  tile_calibration.cpp
  tile_pass.cpp
  tile_operator.cpp
)
target_include_directories(npr_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(npr_node PUBLIC npr_shared npr_render npr_calibration PRIVATE npr_warnings nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)

add_executable(npr-render-node main.cpp)
target_link_libraries(npr-render-node PRIVATE npr_node CLI11::CLI11 npr_warnings)
