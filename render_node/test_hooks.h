// The render node's test hooks, for the wall tests only. They come from the environment
// (NPR_NODE_TEST_HOOKS="drop-delta=30,exit-after=100,corrupt-textures=1"), never from the command
// line, so the options and the --help a technician reads are the production ones.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace npr {

struct NodeTestHooks {
    std::optional<uint64_t> dropDelta; ///< lose this frame's delta on arrival (once)
    uint64_t exitAfter = 0;            ///< exit after presenting this many frames (0: never)
    uint64_t corruptTextures = 0;      ///< damage the first this many texture messages
};

/// Parses `text` (comma-separated key=value); InputError naming NPR_NODE_TEST_HOOKS for an
/// unknown key or a value that is not a number.
NodeTestHooks parseNodeTestHooks(const std::string& text);
/// The hooks of this process's environment (none when NPR_NODE_TEST_HOOKS is unset).
NodeTestHooks nodeTestHooksFromEnvironment();

} // namespace npr
