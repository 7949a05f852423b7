// Writing a layer's buffer stack to a multi-channel OpenEXR file and reading it back bit-exact.
#pragma once

#include "canvas/buffer_stack.h"

#include <filesystem>
#include <memory>

namespace npr {

/// 32-bit float channels colour.R, colour.Y, colour.B, size, orientation.x, orientation.y,
/// shape, losslessly compressed. Throws InputError naming the file on failure.
void writeBufferStack(const std::filesystem::path& file, const BufferStack& stack);

/// Reads a stack of the given geometry. Throws InputError naming the file when it cannot be
/// read or its size or channels do not match.
std::unique_ptr<BufferStack> readBufferStack(const std::filesystem::path& file,
                                             const BufferGeometry& geometry);

} // namespace npr
