// Input benchmarks: a digitizer's reports through decoder, frame assembler and tracker (what
// one source thread does per report), and TUIO bundles through liblo and the decoder.
#include "input/hid_frames.h"
#include "input/hid_transport.h"
#include "input/tuio.h"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace npr::input {
namespace {

const std::filesystem::path kSource = NPR_SOURCE_DIR;

/// Every report of a recording, decoded, assembled and tracked; items = reports.
void BM_HidReportToFrame(benchmark::State& state) {
    static const char* const kFiles[] = {"3m_0596_0506", "egalax_0eef_790a", "elo_04e7_0080",
                                         "ilitek_222a_001c"};
    const std::string name = kFiles[state.range(0)];
    const HidRecording rec = readHidRecording(
        (kSource / "tests/data/fixtures/hid" / (name + ".synthetic.hid")).string());
    const HidDescriptor d = parseHidDescriptor(rec.descriptor, name);
    const TouchLayout layout = findTouchLayout(d, name);
    FrameAssembler assembler(layout);
    ContactTracker tracker(layout, {});
    RawReport r;
    TouchFrame out;
    std::string error;
    size_t contacts = 0;
    double t = 0;
    for (auto _ : state) {
        for (const auto& e : rec.events) {
            if (!decodeTouchReport(d, layout, rec.report(e), r, error))
                state.SkipWithError(error.c_str());
            assembler.add(r, t += 0.008, [&](const AssembledFrame& f) {
                tracker.update(f, out);
                contacts += out.contacts.size();
            });
        }
        benchmark::DoNotOptimize(contacts);
    }
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(rec.events.size()));
    state.SetLabel(name);
}
BENCHMARK(BM_HidReportToFrame)->DenseRange(0, 3);

/// The sender's 13 bundles (tests/fuzz/corpus/tuio) through liblo's parser and the decoder.
void BM_TuioBundle(benchmark::State& state) {
    std::vector<std::vector<uint8_t>> bundles;
    for (int i = 0; i < 13; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "bundle_%02d", i);
        std::ifstream in(kSource / "tests/fuzz/corpus/tuio" / name, std::ios::binary);
        bundles.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    TuioReceiver receiver(0);
    size_t contacts = 0;
    const TuioDecoder::OnFrame count = [&](const TouchFrame& f) { contacts += f.contacts.size(); };
    for (auto _ : state) {
        for (const auto& b : bundles)
            receiver.dispatch(b, count);
        benchmark::DoNotOptimize(contacts);
    }
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(bundles.size()));
}
BENCHMARK(BM_TuioBundle);

} // namespace
} // namespace npr::input

BENCHMARK_MAIN();
