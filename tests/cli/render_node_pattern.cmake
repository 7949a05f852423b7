# npr-render-node --pattern: headless, the pattern is drawn once through the tile's
# calibration into --last-frame. White through the layout blend: full at the tile's outer
# corner, faded at its inner edges.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${NODE} --config ${CONFIG} --tile 0 --headless --pattern white --last-frame ${OUT}/white.png
                RESULT_VARIABLE rc ERROR_VARIABLE log OUTPUT_VARIABLE log2)
if(NOT rc EQUAL 0 OR NOT EXISTS ${OUT}/white.png OR NOT "${log}${log2}" MATCHES "through the calibration")
  message(FATAL_ERROR "pattern: ${rc} ${log} ${log2}")
endif()
execute_process(COMMAND ${NODE} --config ${CONFIG} --tile 0 --headless --pattern gray:300 RESULT_VARIABLE rc ERROR_VARIABLE log OUTPUT_VARIABLE log2)
if(rc EQUAL 0 OR NOT "${log}${log2}" MATCHES "the grey level must be 0..255")
  message(FATAL_ERROR "a bad pattern was accepted: ${log} ${log2}")
endif()
