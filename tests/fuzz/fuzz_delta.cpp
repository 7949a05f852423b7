// Fuzz target: the delta frame decoder, reached past the checksum by sealing the input as a
// delta payload. What decodes must encode to bytes that decode to the same frame.
#include "protocol/delta.h"
#include "protocol/message.h"

#include <cstdlib>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::vector<uint8_t> message(npr::kWireHeaderSize + size);
    if (size)
        std::memcpy(message.data() + npr::kWireHeaderSize, data, size);
    npr::sealMessage(npr::MessageType::Delta, message);
    npr::DeltaFrame frame, again;
    std::string error;
    if (!npr::decodeDelta(message, frame, error)) {
        if (error.empty())
            std::abort();
        return 0;
    }
    npr::DeltaView view;
    view.session = frame.session;
    view.frame = frame.frame;
    view.stateHash = frame.stateHash;
    view.layers = frame.hasLayers ? &frame.layers : nullptr;
    view.parameters = frame.parameters;
    view.hasOverlay = frame.hasOverlay;
    view.overlay = frame.overlay;
    view.created = frame.created;
    view.createdLayer = frame.createdLayer;
    view.layer = frame.layer;
    view.updated = frame.updated;
    view.removed = frame.removed;
    std::vector<uint8_t> bytes;
    npr::encodeDelta(view, bytes);
    if (!npr::decodeDelta(bytes, again, error))
        std::abort();
    if (again.frame != frame.frame || again.created.size() != frame.created.size() ||
        again.updated.size() != frame.updated.size() || again.removed != frame.removed ||
        again.layers != frame.layers || again.hasOverlay != frame.hasOverlay ||
        again.overlay != frame.overlay)
        std::abort();
    for (size_t i = 0; i < frame.created.size(); ++i)
        if (std::memcmp(&again.created[i], &frame.created[i], sizeof(npr::Primitive)) != 0)
            std::abort();
    return 0;
}
