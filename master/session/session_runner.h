// SessionRunner: plays a session's events frame by frame into a canvas.
#pragma once

#include "interface/interface.h"
#include "journal/input_recorder.h"
#include "session/session.h"
#include "tools/contact_tools.h"

#include <vector>

namespace npr {

class SessionRunner {
  public:
    SessionRunner(const Session& session, Canvas& canvas);

    /// Applies the events of the current frame (instant ones first, then every contact path's
    /// position for this frame). Does not step the canvas. Throws InputError (a source image
    /// that cannot be read) or CanvasError (a layer operation that makes no sense), each naming
    /// the session file and the event.
    void applyFrame(uint64_t frame);
    bool finished(uint64_t frame) const { return frame >= session_.length; }
    ContactTools& contacts() { return contacts_; }
    /// Reports every input it applies (the journal); its contacts are source `source`.
    void setRecorder(InputRecorder* recorder, int source = 0) {
        recorder_ = recorder, source_ = source;
    }
    /// Contacts go through the palettes first (gestures on them, owners for the rest).
    void setInterface(ui::Interface* ui) { ui_ = ui; }

  private:
    void apply(const SessionEvent& e, size_t index);
    uint32_t layerId(const SessionEvent& e, size_t index);
    template <class F> void layerOp(const char* op, uint32_t id, F&& apply, int to = 0);

    const Session& session_;
    Canvas& canvas_;
    ContactTools contacts_;
    InputRecorder* recorder_ = nullptr;
    ui::Interface* ui_ = nullptr;
    int source_ = 0;
    size_t next_ = 0; ///< first event not yet started
    struct ActivePath {
        const SessionEvent* event;
        std::vector<float> lengths; ///< cumulative arc length at each point
    };
    std::vector<ActivePath> paths_;
};

} // namespace npr
