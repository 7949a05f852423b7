# npr-input points then npr-calibrate touch: four aimed touches from a digitizer recording
# become the touch calibration of a wall config, which the master accepts.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
configure_file(${CONFIG} ${OUT}/wall.json COPYONLY)
execute_process(COMMAND ${INPUT} points --config ${OUT}/wall.json --hid-replay ${REPLAY} --fast --grid 2x2 --out ${OUT}/touches.json
                RESULT_VARIABLE rc ERROR_VARIABLE log)
if(NOT rc EQUAL 0 OR NOT log MATCHES "target 4 of 4: sensor \\(0\\.89")
  message(FATAL_ERROR "npr-input points: ${log}")
endif()
execute_process(COMMAND ${CALIBRATE} touch --config ${OUT}/wall.json --points ${OUT}/touches.json RESULT_VARIABLE rc ERROR_VARIABLE log)
if(NOT rc EQUAL 0 OR NOT log MATCHES "from 4 of 4 targets")
  message(FATAL_ERROR "npr-calibrate touch: ${log}")
endif()
file(READ ${OUT}/wall.json text)
# 0.1 -> 100 px and 0.9 -> 540 px: 550 canvas pixels per sensor width.
if(NOT text MATCHES "\"sensorToCanvas\": ?\\[[ \n]*(549\\.[5-9]|550\\.)")
  message(FATAL_ERROR "the mapping is not the one touched:\n${text}")
endif()
execute_process(COMMAND ${MASTER} --config ${OUT}/wall.json --check RESULT_VARIABLE rc ERROR_VARIABLE log)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the config with its touch mapping does not check: ${log}")
endif()
