# house.gl_check_catches_planted_call: `scripts/house gl` passes a small tree whose only gl* text
# sits in comments, string literals and glm::/glfw names, then fails once master/planted.cpp
# calls glClear, and names that file.
# Run as: cmake -DPYTHON=<python3> -DHOUSE=<scripts/house> -DOUT=<scratch dir> -P planted_gl_call.cmake
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT}/master ${OUT}/shared/render)
file(WRITE ${OUT}/shared/render/draw.cpp "void draw() {\n    glClear(0);\n}\n")
file(WRITE ${OUT}/master/clean.cpp [=[
// glClear(0); is for shared/render only
#include <glm/vec2.hpp>
const char* kShader = R"glsl(void main() { glDrawArrays(0); })glsl";
void clean() {
    glm::vec2 v{1.0f, 2.0f};
    const char* s = "glClear(0);";
    /* glFinish(); */
}
]=])
execute_process(COMMAND ${PYTHON} ${HOUSE} gl --root ${OUT} RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "house gl fails a tree with no gl* call outside shared/render (${rc}):\n${log}")
endif()

file(WRITE ${OUT}/master/planted.cpp "void planted() {\n    glClear(0);\n}\n")
execute_process(COMMAND ${PYTHON} ${HOUSE} gl --root ${OUT} RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
if(rc EQUAL 0 OR NOT log MATCHES "master/planted\\.cpp:2: ")
  message(FATAL_ERROR "house gl misses the glClear call planted in master/planted.cpp (${rc}):\n${log}")
endif()
message(STATUS "house gl catches the planted call: ${log}")
