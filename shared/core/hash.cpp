// StateHasher over xxHash's XXH3 streaming API.
#include "core/hash.h"

#include <cstdio>
#include <xxhash.h>

namespace npr {

StateHasher::StateHasher() : state_(XXH3_createState()) {
    XXH3_64bits_reset(static_cast<XXH3_state_t*>(state_));
}
StateHasher::~StateHasher() {
    XXH3_freeState(static_cast<XXH3_state_t*>(state_));
}

void StateHasher::bytes(const void* data, size_t size) {
    if (size)
        XXH3_64bits_update(static_cast<XXH3_state_t*>(state_), data, size);
}

uint64_t StateHasher::digest() const {
    return XXH3_64bits_digest(static_cast<XXH3_state_t*>(state_));
}

uint64_t hashBytes(const void* data, size_t size) {
    return XXH3_64bits(data, size);
}

std::string hexDigest(uint64_t h) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

} // namespace npr
