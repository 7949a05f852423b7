# calibration: blend and black-level maps, homographies, warps, MPCDI, structured light and
# the npr-calibrate tool. Depends on shared only.
add_library(npr_calibration STATIC
  blend.cpp
  capture.cpp
  wall_calibration.cpp
  homography.cpp
  mpcdi.cpp
  pfm.cpp
  projection.cpp
  response.cpp
  structured_light.cpp
  warp.cpp
  zip_archive.cpp
)
# Headers are included with their folder ("calibration/warp.h"), as shared's are with theirs.
target_include_directories(npr_calibration PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(npr_calibration PUBLIC npr_shared spdlog::spdlog PRIVATE OpenMP::OpenMP_CXX npr_warnings PkgConfig::LIBZIP pugixml nlohmann_json::nlohmann_json)
target_sources(npr_calibration PRIVATE tool.cpp)

# The command line (CLI11) belongs to the executable alone.
add_executable(npr-calibrate main.cpp command_line.cpp)
target_link_libraries(npr-calibrate PRIVATE npr_calibration CLI11::CLI11 npr_warnings)
