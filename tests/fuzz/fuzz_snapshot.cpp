// Fuzz target: the snapshot decoder (zstd body included; the region grid or its digest, the
// regions held, their sums and versions), reached past the checksum by sealing the input as
// a snapshot payload. What decodes must survive a re-encode unchanged.
#include "protocol/message.h"
#include "protocol/snapshot.h"

#include <cstdlib>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::vector<uint8_t> message(npr::kWireHeaderSize + size);
    if (size)
        std::memcpy(message.data() + npr::kWireHeaderSize, data, size);
    npr::sealMessage(npr::MessageType::Snapshot, message);
    npr::Snapshot snapshot, again;
    std::string error;
    if (!npr::decodeSnapshot(message, snapshot, error)) {
        if (error.empty())
            std::abort();
        return 0;
    }
    if (!npr::decodeSnapshot(npr::encodeSnapshot(snapshot, 1), again, error))
        std::abort();
    if (again.frame != snapshot.frame || again.scene != snapshot.scene ||
        again.layers != snapshot.layers || again.records.size() != snapshot.records.size() ||
        again.gridIncluded != snapshot.gridIncluded || again.gridDigest != snapshot.gridDigest ||
        again.grid != snapshot.grid || again.regions != snapshot.regions ||
        again.sums != snapshot.sums || again.versions != snapshot.versions)
        std::abort();
    for (size_t l = 0; l < snapshot.records.size(); ++l)
        if (again.records[l].size() != snapshot.records[l].size() ||
            (!snapshot.records[l].empty() &&
             std::memcmp(again.records[l].data(), snapshot.records[l].data(),
                         snapshot.records[l].size() * sizeof(npr::Primitive)) != 0))
            std::abort();
    if (again.lines != snapshot.lines)
        std::abort();
    return 0;
}
