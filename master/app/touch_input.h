// Touch on the canvas: the input hub's contacts (HID digitizers, TUIO, tile windows) applied
// to the canvas once a frame, each contact driving its own tool, every one journaled.
#pragma once

#include "input/input_hub.h"
#include "interface/interface.h"
#include "journal/input_recorder.h"
#include "protocol/message.h"
#include "tools/contact_tools.h"

#include <nlohmann/json_fwd.hpp>

#include <map>
#include <memory>
#include <vector>

namespace npr {

class Canvas;

class TouchInput {
  public:
    static constexpr int kSource = 2; ///< the journal's source number for these contacts

    TouchInput(Canvas& canvas, const input::InputConfig& config);
    /// Opens the sources and starts reading (the wall master does so at its first frame, so
    /// that nothing waits through the tiles' start-up).
    void start();

    /// A tile window's pointer (the broadcaster hands it on as it arrives; stamped now).
    void fromWindow(const InputMessage& m);
    /// Applies everything read since the last frame; returns when the oldest of it was read
    /// (monotonic microseconds), 0 when nothing came. `paused`: new contacts and moves are
    /// dropped (the canvas is frozen), lifts still end the gestures that were going on.
    uint64_t apply(bool paused = false);

    ContactTools& contacts() { return contacts_; }
    void setRecorder(InputRecorder* recorder) { recorder_ = recorder; }
    /// Contacts go through the palettes first (gestures on them, owners for the rest).
    void setInterface(ui::Interface* ui) { ui_ = ui; }
    nlohmann::json statsJson() const;
    /// The contacts down now: [{"id", "source" (the key's top byte), "x", "y"}] in canvas px.
    nlohmann::json contactsJson() const;

  private:
    ContactTools contacts_;
    input::InputConfig config_;
    std::unique_ptr<input::InputHub> hub_;
    std::vector<input::CanvasTouch> events_;
    InputRecorder* recorder_ = nullptr;
    ui::Interface* ui_ = nullptr;
    uint64_t applied_ = 0, windowEvents_ = 0, ignored_ = 0;
    std::map<uint32_t, glm::vec2> down_; ///< by key: where each contact down is now
};

/// The earlier of two stamps, 0 meaning none.
inline uint64_t oldest(uint64_t a, uint64_t b) {
    return !a ? b : !b ? a : std::min(a, b);
}

} // namespace npr
