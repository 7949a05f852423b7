// buildProgram.
#include "render/gl_program.h"

#include "render/headless_egl.h"

#include <epoxy/gl.h>

#include <vector>

namespace npr {

unsigned buildProgram(const std::string& what,
                      std::initializer_list<std::pair<unsigned, std::string>> stages) {
    const unsigned program = glCreateProgram();
    std::vector<unsigned> shaders;
    for (const auto& [type, source] : stages) {
        const unsigned shader = glCreateShader(type);
        const char* text = source.c_str();
        glShaderSource(shader, 1, &text, nullptr);
        glCompileShader(shader);
        GLint ok = 0;
        glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
        if (!ok) {
            char log[2048];
            glGetShaderInfoLog(shader, sizeof log, nullptr, log);
            glDeleteShader(shader);
            for (unsigned s : shaders)
                glDeleteShader(s);
            glDeleteProgram(program);
            throw GlError(what + ": shader does not compile: " + log);
        }
        glAttachShader(program, shader);
        shaders.push_back(shader);
    }
    glLinkProgram(program);
    for (unsigned s : shaders)
        glDeleteShader(s);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[2048];
        glGetProgramInfoLog(program, sizeof log, nullptr, log);
        glDeleteProgram(program);
        throw GlError(what + ": shaders do not link: " + log);
    }
    return program;
}

} // namespace npr
