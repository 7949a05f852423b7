// Fuzz target: what the status page's handlers read of a request (master/operator/
// operator_api.h): the JSON body of each action and the tile in a path. A body that parses
// yields a request the frame loop can carry out: a known pattern or off, a tile in range.
#include "operator/operator_api.h"
#include "protocol/operator_messages.h"

#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    using npr::op::Action;
    for (Action action : {Action::Pattern, Action::Clear, Action::Pause, Action::Checkpoint}) {
        npr::op::Request r;
        r.action = action;
        std::string error;
        if (!npr::op::parseBody(text, r, error)) {
            if (error.empty())
                std::abort(); // a refusal says why
            continue;
        }
        if (action == Action::Pattern && r.pattern != "off" &&
            !npr::checkSetupPattern(r.pattern, error))
            std::abort();
    }
    int tile = 0;
    std::string error;
    if (npr::op::parseTile(text, true, tile, error) &&
        (tile < npr::op::kAllTiles || tile > 1023 || (tile == npr::op::kAllTiles && text != "all")))
        std::abort();
    return 0;
}
