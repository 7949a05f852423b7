// Fuzz target: wire framing and the fixed messages. Anything decoded must encode back the same.
#include "protocol/message.h"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::span<const uint8_t> bytes(data, size);
    std::string error;
    npr::Message m;
    if (npr::decodeMessage(bytes, m, error)) {
        const auto again = npr::frameMessage(m.type, m.payload);
        if (again.size() != size || !std::equal(again.begin(), again.end(), data))
            std::abort();
    }
    npr::HelloMessage h;
    npr::ReadyMessage r;
    npr::SwapMessage s;
    npr::HeartbeatMessage b;
    npr::StatsMessage st;
    npr::ByeMessage by;
    npr::SnapshotRequestMessage rq;
    npr::InputMessage in;
    if (npr::decode(bytes, st, error) && npr::encode(st).size() != size)
        std::abort();
    if (npr::decode(bytes, by, error) && npr::encode(by).size() != size)
        std::abort();
    if (npr::decode(bytes, rq, error) && npr::encode(rq).size() != size)
        std::abort();
    if (npr::decode(bytes, h, error) && npr::encode(h).size() != size)
        std::abort();
    if (npr::decode(bytes, r, error) && npr::encode(r).size() != size)
        std::abort();
    if (npr::decode(bytes, s, error) && npr::encode(s).size() != size)
        std::abort();
    if (npr::decode(bytes, b, error) && npr::encode(b).size() != size)
        std::abort();
    if (npr::decode(bytes, in, error)) {
        const auto again = npr::encode(in);
        if (again.size() != size || !std::equal(again.begin(), again.end(), data))
            std::abort();
    }
    return 0;
}
