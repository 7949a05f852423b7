// The broadcaster's buffer pictures (protocol/buffer_image.h): render nodes hold no buffers,
// so a tile given over to a buffer, and the canvas tiles while the palette's view is on, get
// the active layer's buffer as a picture drawn here (canvas/buffer_view.h), at most four times
// a second and only when the picture differs from the one sent last (a node that joins gets
// them again).
#include "broadcast/broadcaster.h"

#include "canvas/buffer_view.h"
#include "core/hash.h"
#include "protocol/buffer_image.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace npr {

void WallBroadcaster::noteBufferChanges(const Canvas& canvas, const ChangeSet& changes) {
    const uint32_t layer = canvas.hasActiveLayer() ? canvas.activeLayer().id : 0;
    buffersChanged_ = buffersChanged_ || changes.dirtyTiles > 0 || layer != bufferLayer_;
    bufferLayer_ = layer;
}

void WallBroadcaster::publishBufferImages(const Canvas& canvas) {
    const uint8_t shown = canvas.parameters().shownBuffer;
    const bool any = std::find(tileViews_.begin(), tileViews_.end(), true) != tileViews_.end();
    if (!shown && overlaySent_) { // the palette's view is off: the canvas tiles show the canvas
        BufferImageMessage off;
        off.view = 0, off.overlay = true, off.frame = canvas.frame();
        publish(globalTopic(), encode(off), encoder_.grid().global());
        overlaySent_ = false, ++bufferImagesSent_;
        for (int view = 0; view < kBufferViewCount; ++view) // on again: sent again
            bufferImageSent_[size_t(view) * 2 + 1] = 0;
    }
    const auto now = std::chrono::steady_clock::now();
    if ((!any && !shown) || !canvas.hasActiveLayer() || now < nextBufferImage_ ||
        !(buffersChanged_ || shown != shownSent_))
        return;
    nextBufferImage_ = now + std::chrono::milliseconds(250);
    buffersChanged_ = false, shownSent_ = shown;
    const auto [w, h] = bufferViewSize(canvas.config().width, canvas.config().height);
    for (int view = 0; view < kBufferViewCount; ++view) {
        const bool overlay = shown == view + 1;
        if (!tileViews_[size_t(view)] && !overlay)
            continue;
        const Image picture = renderBufferView(*canvas.activeLayer().stack, BufferView(view), w, h,
                                               bufferViewSpacing(w, h));
        BufferImageMessage m;
        m.view = uint8_t(view), m.layer = canvas.activeLayer().id, m.frame = canvas.frame();
        m.width = w, m.height = h;
        m.rgb.resize(size_t(w) * size_t(h) * 3);
        for (size_t i = 0; i < m.rgb.size(); ++i)
            m.rgb[i] = uint8_t(std::lround(std::clamp(picture.pixels[i], 0.0f, 1.0f) * 255.0f));
        const uint64_t hash = hashBytes(m.rgb.data(), m.rgb.size());
        for (const bool forOverlay : {false, true}) {
            if (forOverlay ? !overlay : !tileViews_[size_t(view)])
                continue;
            uint64_t& last = bufferImageSent_[size_t(view) * 2 + forOverlay];
            if (last == hash)
                continue; // the same picture: nothing to send
            m.overlay = forOverlay;
            publish(globalTopic(), encode(m), encoder_.grid().global());
            last = hash, ++bufferImagesSent_;
            overlaySent_ = overlaySent_ || forOverlay;
        }
    }
}

void WallBroadcaster::resendBufferImages() {
    bufferImageSent_.fill(0);
    buffersChanged_ = true, shownSent_ = 0xff;
}

} // namespace npr
