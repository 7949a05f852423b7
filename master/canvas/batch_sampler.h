// Sampling the buffers for a whole run of primitives at once: the step's inner loop, vectorised.
#pragma once

#include "canvas/buffer_stack.h"
#include "primitives/primitive.h"

#include <cstdint>

namespace npr {

/// New field values for n primitives, read from the persistent buffers at each primitive's
/// position: the same arithmetic as samplePrimitive, lane by lane. The loop is written for the
/// compiler to vectorise (gathers for the bilinear taps); an AVX2 clone is chosen at run time
/// where the CPU has it. Floating-point contraction is off project-wide, so every clone gives
/// the same bits and a replay matches on any machine.
struct SampledFields {
    float* size;
    float* angle;
    float* shape;
    uint32_t* rgba;
};
void sampleBatch(const BufferStack& stack, const LayerDefaults& defaults,
                 const Primitive* primitives, uint32_t count, const SampledFields& out);

/// The instantaneous buffers at each primitive, sampled in the same pass.
struct InstantFields {
    float* erase;
    float* motionX;
    float* motionY;
};
/// sampleBatch that also samples the erase and motion buffers (for tiles where they were
/// written). The persistent fields are read at the primitives' current places; the step
/// resamples the few that move.
void sampleBatch(const BufferStack& stack, const LayerDefaults& defaults,
                 const Primitive* primitives, uint32_t count, const SampledFields& out,
                 const InstantFields& instant);

} // namespace npr
