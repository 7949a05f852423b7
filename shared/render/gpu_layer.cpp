// GpuLayer: sorted per-kind record arrays mirrored into GL buffers, changes scattered on the GPU.
#include "render/gpu_layer.h"

#include "render/gl_program.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <string>

namespace npr {
namespace {

/// Copies record i of the update list to its index in the instance buffer (8 words a record).
constexpr const char* kScatter = R"(#version 450 core
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Indices { uint indices[]; };
layout(std430, binding = 1) readonly buffer Records { uvec4 records[]; };
layout(std430, binding = 2) buffer Instances { uvec4 instances[]; };
uniform uint uCount;
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= uCount) return;
    uint to = indices[i];
    instances[2u * to] = records[2u * i];
    instances[2u * to + 1u] = records[2u * i + 1u];
}
)";

} // namespace

GpuLayer::GpuLayer() {
    for (Kind& k : kinds_)
        glCreateBuffers(1, &k.buffer);
    scatterProgram_ = buildProgram("scatter", {{GL_COMPUTE_SHADER, kScatter}});
    uScatterCount_ = glGetUniformLocation(scatterProgram_, "uCount");
    glCreateBuffers(1, &scatterIndices_);
    glCreateBuffers(1, &scatterRecords_);
}

GpuLayer::~GpuLayer() {
    for (Kind& k : kinds_)
        glDeleteBuffers(1, &k.buffer);
    glDeleteBuffers(1, &scatterIndices_);
    glDeleteBuffers(1, &scatterRecords_);
    glDeleteProgram(scatterProgram_);
}

void GpuLayer::reset(std::span<const Primitive> sortedById) {
    for (Kind& k : kinds_) {
        k.records.clear();
        k.changed.clear();
        k.removed = 0;
        k.full = true;
    }
    for (const Primitive& p : sortedById)
        kinds_[size_t(p.kind)].records.push_back(p);
}

void GpuLayer::touch(Kind& k, size_t index) {
    // Records past what the GPU has go up with the appended range anyway.
    if (!k.full && index < k.uploadedSize)
        k.changed.push_back(uint32_t(index));
}

void GpuLayer::create(const Primitive& p) {
    Kind& k = kinds_[size_t(p.kind)];
    if (!k.records.empty() && k.records.back().id >= p.id) {
        // Out of order (not expected from the master): insert where it belongs, upload all.
        auto it = std::lower_bound(k.records.begin(), k.records.end(), p.id,
                                   [](const Primitive& r, uint32_t id) { return r.id < id; });
        if (it != k.records.end() &&
            it->id == p.id) { // its removed record, not compacted yet: revived in place
            if (!(it->flags & kPrimitiveAlive) && k.removed)
                --k.removed;
            *it = p;
            touch(k, size_t(it - k.records.begin()));
            return;
        }
        k.records.insert(it, p);
        k.full = true;
        return;
    }
    k.records.push_back(p);
}

Primitive* GpuLayer::find(uint32_t id, Kind** owner) {
    for (Kind& k : kinds_) {
        auto it = std::lower_bound(k.records.begin(), k.records.end(), id,
                                   [](const Primitive& r, uint32_t v) { return r.id < v; });
        if (it != k.records.end() && it->id == id && (it->flags & kPrimitiveAlive)) {
            *owner = &k;
            return &*it;
        }
    }
    return nullptr;
}

void GpuLayer::update(const Primitive& p) {
    Kind* k = nullptr;
    Primitive* r = find(p.id, &k);
    if (!r)
        return create(p);
    if (r->kind != p.kind) {
        remove(p.id);
        return create(p);
    }
    *r = p;
    touch(*k, size_t(r - k->records.data()));
}

void GpuLayer::remove(uint32_t id) {
    Kind* k = nullptr;
    Primitive* r = find(id, &k);
    if (!r)
        return;
    // Transparent and dead until compaction: order and indices of the rest stay put.
    r->rgba &= 0x00ffffffu;
    r->flags &= uint8_t(~kPrimitiveAlive);
    ++k->removed;
    touch(*k, size_t(r - k->records.data()));
}

void GpuLayer::scatter(Kind& k) {
    std::sort(k.changed.begin(), k.changed.end());
    k.changed.erase(std::unique(k.changed.begin(), k.changed.end()), k.changed.end());
    const size_t n = k.changed.size();
    scatterStaging_.resize(n);
    for (size_t i = 0; i < n; ++i)
        scatterStaging_[i] = k.records[k.changed[i]];
    if (n > scatterCapacity_) {
        scatterCapacity_ = std::max<size_t>(256, n * 2);
        glNamedBufferData(scatterIndices_, GLsizeiptr(scatterCapacity_ * sizeof(uint32_t)), nullptr,
                          GL_STREAM_DRAW);
        glNamedBufferData(scatterRecords_, GLsizeiptr(scatterCapacity_ * sizeof(Primitive)),
                          nullptr, GL_STREAM_DRAW);
    }
    glNamedBufferSubData(scatterIndices_, 0, GLsizeiptr(n * sizeof(uint32_t)), k.changed.data());
    glNamedBufferSubData(scatterRecords_, 0, GLsizeiptr(n * sizeof(Primitive)),
                         scatterStaging_.data());
    glUseProgram(scatterProgram_);
    glUniform1ui(uScatterCount_, GLuint(n));
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, scatterIndices_);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, scatterRecords_);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, k.buffer);
    glDispatchCompute(GLuint((n + 63) / 64), 1, 1);
    glMemoryBarrier(GL_VERTEX_ATTRIB_ARRAY_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);
    uploaded_ += n * (sizeof(uint32_t) + sizeof(Primitive));
}

void GpuLayer::flush() {
    uploaded_ = 0;
    for (Kind& k : kinds_) {
        if (k.removed * 4 > k.records.size() && k.removed > 64) {
            std::erase_if(k.records,
                          [](const Primitive& p) { return !(p.flags & kPrimitiveAlive); });
            k.removed = 0;
            k.full = true;
        }
        if (k.records.size() > k.capacity) {
            k.capacity = std::max<size_t>(1024, k.records.size() * 3 / 2);
            glNamedBufferData(k.buffer, GLsizeiptr(k.capacity * sizeof(Primitive)), nullptr,
                              GL_DYNAMIC_DRAW);
            k.full = true;
        }
        // Many scattered changes cost more as a list than as one upload of everything.
        if (k.changed.size() * 8 > k.uploadedSize)
            k.full = true;
        if (k.full) {
            if (!k.records.empty())
                glNamedBufferSubData(k.buffer, 0, GLsizeiptr(k.records.size() * sizeof(Primitive)),
                                     k.records.data());
            uploaded_ += k.records.size() * sizeof(Primitive);
        } else {
            if (!k.changed.empty())
                scatter(k);
            if (k.records.size() > k.uploadedSize) {
                const size_t bytes = (k.records.size() - k.uploadedSize) * sizeof(Primitive);
                glNamedBufferSubData(k.buffer, GLintptr(k.uploadedSize * sizeof(Primitive)),
                                     GLsizeiptr(bytes), k.records.data() + k.uploadedSize);
                uploaded_ += bytes;
            }
        }
        k.uploadedSize = k.records.size();
        k.changed.clear();
        k.full = false;
    }
    lines_.flush();
    uploaded_ += lines_.uploadedBytes();
}

size_t GpuLayer::size() const {
    size_t n = 0;
    for (const Kind& k : kinds_)
        n += k.records.size() - k.removed;
    return n;
}

} // namespace npr
