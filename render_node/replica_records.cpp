// The replica: how the records of a frame's parts change it (departures before arrivals),
// and the sums that check it.
#include "replica.h"

#include <algorithm>
#include <utility>

namespace npr {

namespace {

bool byId(const Primitive& a, const Primitive& b) {
    return a.id < b.id;
}

std::vector<Primitive>::iterator lowerBound(std::vector<Primitive>& records, uint32_t id) {
    return std::lower_bound(records.begin(), records.end(), id,
                            [](const Primitive& p, uint32_t v) { return p.id < v; });
}

} // namespace

bool Replica::removeAll(std::span<const DeltaFrame* const> parts, std::string& why) {
    for (const DeltaFrame* d : parts) {
        if (d->removed.empty())
            continue;
        ReplicaLayer* l = findLayer(d->layer);
        if (!l)
            return why = "removals in unknown layer " + std::to_string(d->layer), false;
        for (uint32_t id : d->removed) {
            Primitive* p = l->find(id);
            if (!p)
                return why = "the removal of unknown primitive " + std::to_string(id), false;
            sums_[homeOf(*d)] -= recordHash(l->info.id, *p);
            p->flags = 0;
            ++l->removed;
        }
    }
    return true;
}

bool Replica::createAll(std::span<const DeltaFrame* const> parts, std::string& why) {
    // Records older than a layer's newest (an undo, or one arriving from a region it does not
    // hold) are gathered per layer and merged in once, not inserted one by one.
    std::vector<std::pair<ReplicaLayer*, std::vector<Primitive>>> late;
    for (const DeltaFrame* d : parts)
        for (size_t i = 0; i < d->created.size(); ++i) {
            const Primitive& p = d->created[i];
            ReplicaLayer* l = findLayer(d->createdLayer[i]);
            if (!l)
                return why = "a primitive created in unknown layer " +
                             std::to_string(d->createdLayer[i]),
                       false;
            sums_[homeOf(*d)] += recordHash(l->info.id, p);
            if (l->records.empty() || l->records.back().id < p.id) {
                l->records.push_back(p);
                continue;
            }
            const auto it = lowerBound(l->records, p.id);
            if (it != l->records.end() && it->id == p.id) {
                if (it->flags != 0)
                    return why = "created primitive " + std::to_string(p.id) + " exists already",
                           false;
                *it = p; // over its removed record, still there until the layer is compacted
                --l->removed;
                continue;
            }
            auto entry =
                std::find_if(late.begin(), late.end(), [&](const auto& e) { return e.first == l; });
            if (entry == late.end())
                entry = late.insert(late.end(), {l, {}});
            entry->second.push_back(p);
        }
    for (auto& [l, records] : late) {
        std::sort(records.begin(), records.end(), byId);
        if (std::adjacent_find(records.begin(), records.end(),
                               [](auto& a, auto& b) { return a.id == b.id; }) != records.end())
            return why = "a primitive created twice in one frame", false;
        const auto middle = long(l->records.size());
        l->records.insert(l->records.end(), records.begin(), records.end());
        std::inplace_merge(l->records.begin(), l->records.begin() + middle, l->records.end(), byId);
    }
    return true;
}

bool Replica::updateAll(std::span<const DeltaFrame* const> parts, std::string& why) {
    for (const DeltaFrame* d : parts) {
        if (d->updated.empty())
            continue;
        ReplicaLayer* l = findLayer(d->layer);
        if (!l)
            return why = "changes to unknown layer " + std::to_string(d->layer), false;
        uint64_t& sum = sums_[homeOf(*d)];
        for (const PrimitiveUpdate& u : d->updated) {
            Primitive* p = l->find(u.state.id);
            if (!p)
                return why = "an update of unknown primitive " + std::to_string(u.state.id), false;
            sum -= recordHash(l->info.id, *p);
            applyUpdate(*p, u);
            sum += recordHash(l->info.id, *p);
        }
    }
    for (ReplicaLayer& l : layers_)
        if (l.removed * 4 > l.records.size()) {
            std::erase_if(l.records, [](const Primitive& p) { return p.flags == 0; });
            l.removed = 0;
        }
    return true;
}

bool Replica::checkSums(std::span<const DeltaFrame* const> parts, std::string& why) const {
    for (const DeltaFrame* d : parts) {
        if (!d->hasSum)
            continue;
        const uint32_t r = homeOf(*d);
        if (sums_[r] != d->sum)
            return why = "region " + std::to_string(r) + "'s records differ from the master's",
                   false;
        if (d->global) {
            if (ownHeaderDigest() != d->headerDigest)
                return why = "the layers, background or overlay differ from the master's", false;
        }
    }
    return true;
}

} // namespace npr
