# npr-master --session F --headless --render OUT.png --show-buffer NAME: the active layer's
# buffer instead of the canvas, at --size; an unknown buffer is refused by name.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${MASTER} --session ${SESSION} --headless --frames 20
                        --render ${OUT}/orientation.png --size 200x150 --show-buffer orientation
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${OUT}/orientation.png)
  message(FATAL_ERROR "npr-master --show-buffer orientation exited ${rc}:\n${out}\n${err}")
endif()
if(NOT "${out}${err}" MATCHES "showing the orientation buffer of layer")
  message(FATAL_ERROR "no word of the buffer shown:\n${out}\n${err}")
endif()
execute_process(COMMAND ${MASTER} --session ${SESSION} --headless --render ${OUT}/x.png
                        --show-buffer erase
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT "${out}${err}" MATCHES "show-buffer")
  message(FATAL_ERROR "--show-buffer erase was not refused (${rc}):\n${out}\n${err}")
endif()
message(STATUS "--show-buffer draws the buffer and refuses an unknown one")
