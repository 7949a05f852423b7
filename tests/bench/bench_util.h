// Benchmark helpers: a populated canvas.
#pragma once

#include "canvas/canvas.h"

#include <memory>
#include <random>

namespace npr {

/// Buffers holding a colour gradient and varied sizes and orientations.
inline void fillVaried(BufferStack& s) {
    const BufferGeometry& g = s.geometry();
    for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x) {
            s.colour.at(x, y) = {float(x) / float(g.width), float(y) / float(g.height), 0.3f};
            s.size.at(x, y) = 8.0f + float((x + y) % 32);
            s.orientation.at(x, y) = {float(x % 7) - 3.0f, float(y % 5) - 2.0f};
        }
}

/// A 2800x2100 canvas (the paper's tabletop) with n primitives at uniformly random places
/// (the worst case for memory locality: creation order says nothing about position) over
/// fillVaried's buffers.
inline std::unique_ptr<Canvas> populated(int64_t n, float scale = 0.5f) {
    CanvasConfig config;
    config.width = 2800;
    config.height = 2100;
    config.bufferScale = scale;
    auto canvas = std::make_unique<Canvas>(config);
    canvas->addLayer("bench");
    fillVaried(canvas->activeStack());
    std::mt19937 rng(12345);
    std::uniform_real_distribution<float> ux(0.0f, 2800.0f), uy(0.0f, 2100.0f);
    for (int64_t i = 0; i < n; ++i)
        canvas->createPrimitive(PrimitiveKind::Stroke, 0, ux(rng), uy(rng));
    canvas->step();
    return canvas;
}

} // namespace npr
