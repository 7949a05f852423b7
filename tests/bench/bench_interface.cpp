// Interface and undo benchmarks: what a palette costs the master per frame (its overlay built
// and encoded) and a node (decoded), what undo's copy-on-write adds to a painting step, and
// how long an undo and a redo of a typical stroke take on a 100k-primitive canvas.
#include "bench_util.h"
#include "interface/interface.h"
#include "tools/contact_tools.h"

#include <benchmark/benchmark.h>

#include <numbers>

namespace npr {
namespace {

/// Two palettes facing each other, paint on both, one pie menu open.
struct Table {
    std::unique_ptr<Canvas> canvas = populated(1000);
    ui::Interface ui{*canvas};
    ContactTools tools{*canvas};
    Table() {
        ui.addPalette(0, {700, 1780}, 0.0f);
        ui.addPalette(1, {2100, 320}, std::numbers::pi_v<float>);
        for (size_t p = 0; p < 2; ++p)
            for (int w = 0; w < 6; ++w) {
                const glm::vec2 from = ui.palettes()[p].toCanvas(ui::Palette::wellCentre(w));
                const glm::vec2 to =
                    ui.palettes()[p].toCanvas({-220.0f + 60.0f * float(w), -40.0f});
                ui.down(tools, 0, 1, from);
                ui.move(tools, 0, 1, to);
                ui.up(tools, 0, 1);
            }
        ui.down(tools, 0, 2,
                ui.palettes()[1].toCanvas(ui::layout::kToolButton)); // the menu stays open
    }
};

void BM_InterfaceOverlayBuildAndEncode(benchmark::State& state) {
    Table t;
    Overlay overlay;
    std::vector<uint8_t> bytes;
    for (auto _ : state) {
        t.ui.buildOverlay(overlay);
        encodeOverlay(overlay, bytes);
        benchmark::DoNotOptimize(bytes.data());
    }
    state.counters["shapes"] = double(overlay.shapes.size());
    state.counters["bytes"] = double(bytes.size());
}
BENCHMARK(BM_InterfaceOverlayBuildAndEncode)->Unit(benchmark::kMicrosecond);

void BM_InterfaceOverlayDecode(benchmark::State& state) {
    Table t;
    Overlay overlay, decoded;
    std::vector<uint8_t> bytes;
    t.ui.buildOverlay(overlay);
    encodeOverlay(overlay, bytes);
    std::string error;
    for (auto _ : state)
        benchmark::DoNotOptimize(decodeOverlay(bytes, decoded, error));
}
BENCHMARK(BM_InterfaceOverlayDecode)->Unit(benchmark::kMicrosecond);

/// A hand painting with the colour tool, one dab and one step a frame; with undo on, the
/// tiles it touches first are copied.
void paintSteps(benchmark::State& state, bool undo) {
    auto canvas = populated(100000);
    if (undo)
        canvas->enableUndo();
    ContactTools hand(*canvas);
    ToolSettings& t = canvas->parameters().users[0];
    t.tool = ToolKind::Colour, t.radius = 64;
    glm::vec2 at{200, 300};
    hand.down(1, at, 0);
    for (auto _ : state) {
        at.x += 24.0f;
        if (at.x > 2600)
            at = {200, at.y + 150 > 1900 ? 300.0f : at.y + 150};
        hand.move(1, at);
        canvas->step();
    }
    hand.up(1);
    canvas->step();
    if (undo)
        state.counters["history_MiB"] = double(canvas->history()->bytes()) / double(1 << 20);
}
void BM_PaintStep(benchmark::State& state) {
    paintSteps(state, false);
}
void BM_PaintStepWithUndo(benchmark::State& state) {
    paintSteps(state, true);
}
BENCHMARK(BM_PaintStep)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_PaintStepWithUndo)->Unit(benchmark::kMicrosecond)->UseRealTime();

/// Undo then redo of one typical stroke (a 100 px brush creating strokes across a fifth of
/// the canvas), each followed by the step that shows it.
void BM_UndoRedoStroke(benchmark::State& state) {
    auto canvas = populated(100000);
    canvas->enableUndo();
    ContactTools hand(*canvas);
    ToolSettings& t = canvas->parameters().users[0];
    t.tool = ToolKind::Create, t.radius = 100, t.density = 25;
    hand.down(1, {600, 900}, 0);
    for (int i = 1; i <= 12; ++i) {
        hand.move(1, {600.0f + 50.0f * float(i), 900});
        canvas->step();
    }
    hand.up(1);
    canvas->step();
    for (auto _ : state) {
        canvas->undo();
        canvas->step();
        canvas->redo();
        canvas->step();
    }
    state.counters["record_KiB"] = double(canvas->history()->bytes()) / 1024.0;
}
BENCHMARK(BM_UndoRedoStroke)->Unit(benchmark::kMicrosecond)->UseRealTime();

} // namespace
} // namespace npr

BENCHMARK_MAIN();
