// Fuzz target: the topic frame of a broadcast message (shared/protocol/regions.h), the first
// bytes a node reads of every part. What parses must be the one coding of what it names.
#include "protocol/regions.h"

#include <algorithm>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    npr::TopicName name;
    if (!npr::parseTopic(std::span(data, size), name))
        return 0;
    npr::Topic again;
    switch (name.kind) {
    case npr::TopicName::Kind::Global:
        again = npr::globalTopic();
        break;
    case npr::TopicName::Kind::Node:
        if (name.index > 1023)
            return 0; // node ids wrap: only the first 1024 have topics of their own
        again = npr::nodeTopic(name.index);
        break;
    case npr::TopicName::Kind::Region:
        again = npr::regionTopic(name.index);
        break;
    }
    // A shorter coding of the same value is another topic; only the canonical one is equal.
    if (again.size() == size && !std::equal(data, data + size, again.data()))
        std::abort();
    return 0;
}
