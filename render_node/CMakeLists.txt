# render_node: the replica, the node loop, its calibration and npr-render-node. Depends on shared and calibration.
add_library(npr_node STATIC
  node.cpp
  replica.cpp
  tile_calibration.cpp
)
target_include_directories(npr_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(npr_node PUBLIC npr_shared npr_render npr_calibration PRIVATE npr_warnings nlohmann_json::nlohmann_json)

add_executable(npr-render-node main.cpp)
target_link_libraries(npr-render-node PRIVATE npr_node CLI11::CLI11 npr_warnings)
