# render_node: the replica, the frame-sync client and npr-render-node. Depends on shared only.
add_library(npr_node STATIC
  replica.cpp
)
target_include_directories(npr_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(npr_node PUBLIC npr_shared PRIVATE npr_warnings)
