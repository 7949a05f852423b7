// Fuzz target: the frame part decoder (a region's part or the global part, with its check and
// commit), reached past the checksum by sealing the input as a delta payload. What decodes
// must encode to bytes that decode to the same part.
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
    view.previous = frame.previous;
    view.global = frame.global;
    view.hasSum = frame.hasSum;
    view.sum = frame.sum;
    view.headerDigest = frame.headerDigest;
    view.commitAll = frame.commitAll;
    view.commits = frame.commits;
    view.layers = frame.hasLayers ? &frame.layers : nullptr;
    view.background = frame.background;
    view.hasOverlay = frame.hasOverlay;
    view.overlay = frame.overlay;
    view.created = frame.created;
    view.createdLayer = frame.createdLayer;
    view.layer = frame.layer;
    view.updated = frame.updated;
    view.removed = frame.removed;
    view.createdLines = frame.createdLines;
    view.createdLineLayer = frame.createdLineLayer;
    view.updatedLines = frame.updatedLines;
    view.removedLines = frame.removedLines;
    std::vector<uint8_t> bytes;
    npr::encodeDelta(view, bytes);
    if (!npr::decodeDelta(bytes, again, error))
        std::abort();
    if (again.frame != frame.frame || again.previous != frame.previous ||
        again.global != frame.global || again.sum != frame.sum ||
        again.headerDigest != frame.headerDigest || again.commit != frame.commit ||
        again.commitAll != frame.commitAll || again.commits != frame.commits ||
        again.session != frame.session || again.created.size() != frame.created.size() ||
        again.updated.size() != frame.updated.size() || again.removed != frame.removed ||
        again.layers != frame.layers || again.hasOverlay != frame.hasOverlay ||
        again.overlay != frame.overlay || again.createdLines != frame.createdLines ||
        again.createdLineLayer != frame.createdLineLayer ||
        again.removedLines != frame.removedLines ||
        again.updatedLines.size() != frame.updatedLines.size())
        std::abort();
    for (size_t i = 0; i < frame.updatedLines.size(); ++i) {
        const npr::LineUpdate &a = again.updatedLines[i], &b = frame.updatedLines[i];
        if (a.layer != b.layer || a.points != b.points || a.masks != b.masks ||
            a.state.id != b.state.id || a.state.count != b.state.count)
            std::abort();
    }
    for (size_t i = 0; i < frame.created.size(); ++i)
        if (std::memcmp(&again.created[i], &frame.created[i], sizeof(npr::Primitive)) != 0)
            std::abort();
    return 0;
}
