// NodeTestHooks from NPR_NODE_TEST_HOOKS.
#include "test_hooks.h"

#include "core/error.h"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <sstream>

namespace npr {

NodeTestHooks parseNodeTestHooks(const std::string& text) {
    NodeTestHooks hooks;
    std::istringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        if (item.empty())
            continue;
        const auto eq = item.find('=');
        const std::string key = item.substr(0, eq),
                          value = eq == std::string::npos ? "" : item.substr(eq + 1);
        size_t used = 0;
        uint64_t n = 0;
        try {
            n = std::stoull(value, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (value.empty() || used != value.size())
            throw InputError(std::string("NPR_NODE_TEST_HOOKS"), item + ": expected key=number");
        if (key == "drop-delta")
            hooks.dropDelta = n;
        else if (key == "exit-after")
            hooks.exitAfter = n;
        else if (key == "corrupt-textures")
            hooks.corruptTextures = n;
        else
            throw InputError(std::string("NPR_NODE_TEST_HOOKS"),
                             key + " is not a hook (drop-delta, exit-after, corrupt-textures)");
    }
    return hooks;
}

NodeTestHooks nodeTestHooksFromEnvironment() {
    const char* text = std::getenv("NPR_NODE_TEST_HOOKS");
    if (!text || !*text)
        return {};
    spdlog::warn("test hooks on: {}", text);
    return parseNodeTestHooks(text);
}

} // namespace npr
