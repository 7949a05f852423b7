// The journal: every input that reached the canvas, frame by frame, and periodic checkpoints
// (documents), so that after a crash `npr-master --resume DIR` rebuilds the canvas exactly as
// it was at the last journaled frame (the step is deterministic, so replaying the inputs
// from a checkpoint gives the same state hash).
//
// DIR/checkpoint-<frame>/   a document (document.json, EXR, primitive tables), contacts.json
//                           with every contact that was down, interface.json with the
//                           palettes (their contacts are journaled like any other: the
//                           replay goes through the palettes again), and COMPLETE once whole
// DIR/events-<frame>.jsonl  the inputs after that checkpoint, one JSON object per line:
//   {"f": frame, "e": "down"|"move"|"up", "s": source, "c": contact, "p": [x, y], "u": user}
//   {"f": frame, "e": "parameters", "hex": the parameter buffer's bytes}
//   {"f": frame, "e": "addLayer", "name": ..., "defaults": {...}}
//   {"f": frame, "e": "removeLayer"|"activateLayer"|"showLayer"|"hideLayer", "layer": id}
//   {"f": frame, "e": "moveLayer", "layer": id, "to": index}
//   {"f": frame, "e": "loadImage", "file": ..., "blur": sigma, "fit": "cover"|"stretch",
//    "into": "colour"|"orientation"|"size"|"shape", "strength": s, "tensorScale": sigma,
//    "sizeRange": [min, max]}
//   {"f": frame, "e": "texture", "kind": "stroke"|"image", "index": i, "hash": hex, "name": ...}
//                               a texture joined the library (a session's addTexture, a
//                               picture dropped on a window or into textureDir, a capture):
//                               its bytes in DIR/textures/<hash>.tex
//   {"f": frame, "e": "step"}   the canvas stepped: frame f became f + 1
// Lines are flushed every frame (a killed master loses nothing that was stepped) and synced
// to disk at least every second (a power cut loses at most the last second). Undo and redo
// are replayed from the contacts on the palette like everything else; a checkpoint follows
// each one, so no replay ever needs an undo record from before its checkpoint.
#pragma once

#include "canvas/canvas.h"
#include "interface/interface.h"
#include "journal/input_recorder.h"
#include "tools/contact_tools.h"
#include "tools/source_image.h"

#include <nlohmann/json_fwd.hpp>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace npr {

class Journal final : public InputRecorder {
  public:
    /// Starts a journal in `dir` from the canvas as it is now (a checkpoint is written at once).
    /// `scene` (the render nodes' textures and background) is kept beside, for the resume.
    /// `keepHistory`: the first checkpoint and every input file stay (a time-lapse of the
    /// whole session can be made from them); otherwise only the two newest checkpoints do.
    Journal(std::filesystem::path dir, double checkpointSeconds, const Canvas& canvas,
            const std::map<int, const ContactTools*>& sources, const std::string& scene,
            const ui::Interface* ui = nullptr, bool keepHistory = true);
    ~Journal() override;

    void contactDown(int source, uint32_t contact, glm::vec2 position, int user) override;
    void contactMove(int source, uint32_t contact, glm::vec2 position) override;
    void contactUp(int source, uint32_t contact) override;
    void parametersChanged(const ParameterBuffer& parameters) override;
    void layerAdded(const std::string& name, const LayerDefaults& defaults) override;
    void layerOp(const char* op, uint32_t layer, int to = 0) override;
    void imageLoaded(const std::filesystem::path& file, const SourceImageOptions& options) override;

    /// After every step: the step marker, a flush, a sync once a second, a checkpoint when due.
    void stepped(const Canvas& canvas);
    /// A checkpoint now (the status page's "checkpoint now", and after a clear).
    void checkpoint(const Canvas& canvas);
    /// For the status page: the folder and how long ago the last checkpoint was written.
    const std::filesystem::path& dir() const { return dir_; }
    double secondsSinceCheckpoint() const;

  private:
    /// Textures that joined the library since the last event first, then `event`.
    void write(nlohmann::json& event);
    void put(nlohmann::json& event);
    void journalTextures();

    std::filesystem::path dir_;
    double checkpointSeconds_;
    std::map<int, const ContactTools*> sources_;
    const ui::Interface* ui_ = nullptr;
    bool keepHistory_ = true;
    uint64_t undoMoves_ = 0;
    std::FILE* events_ = nullptr;
    const TextureLibrary* library_ = nullptr;
    std::array<size_t, 2> texturesJournaled_{}; ///< of each kind, in a checkpoint or the events
    uint64_t frame_ = 0;
    std::chrono::steady_clock::time_point lastSync_, lastCheckpoint_;
};

/// What `--resume` rebuilds.
struct Resumed {
    std::unique_ptr<Canvas> canvas;
    std::map<int, std::unordered_map<uint32_t, ContactTools::Contact>> contacts; ///< per source
    uint64_t checkpointFrame = 0;
    uint64_t replayedFrames = 0;
    size_t droppedEvents = 0; ///< inputs after the last step (never shown): not replayed
    std::string scene;
    /// The palettes as they were (checkpoint's interface.json, then every replayed contact
    /// through them again); gestures in progress at the checkpoint are not carried over.
    ui::InterfaceState interface;
};

/// Whether `dir` holds a complete checkpoint to resume from.
bool hasJournal(const std::filesystem::path& dir);

/// Loads the newest complete checkpoint and replays the inputs after it up to the last
/// journaled step. Throws InputError naming the file and line of anything it cannot read.
/// The replay keeps an undo history (`undo`, as the run had) so undo gestures replay too.
Resumed resumeJournal(const std::filesystem::path& dir, const UndoOptions& undo = {});

/// Replays the journal from its oldest checkpoint to its last step, calling `onStep` after
/// every step (a time-lapse renders from there). Returns what a resume would have.
using StepCallback = std::function<void(const Canvas&, const ChangeSet&)>;
Resumed replayJournal(const std::filesystem::path& dir, const StepCallback& onStep,
                      const UndoOptions& undo = {});

/// The frames a journal spans: its oldest checkpoint and its last step (a quick scan).
struct JournalSpan {
    uint64_t firstFrame = 0, lastFrame = 0;
};
JournalSpan journalSpan(const std::filesystem::path& dir);

} // namespace npr
