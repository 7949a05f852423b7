// PointerForwarding: window mouse -> canvas point through the tile's warp -> INPUT message.
#include "pointer_forwarding.h"

#include "master_channel.h"
#include "tile_pass.h"

namespace npr {
namespace {

InputMessage::State wireState(WindowPointer::State s) {
    switch (s) {
    case WindowPointer::State::Down:
        return InputMessage::State::Down;
    case WindowPointer::State::Move:
        return InputMessage::State::Move;
    case WindowPointer::State::Up:
        break;
    }
    return InputMessage::State::Up;
}

} // namespace

PointerForwarding::PointerForwarding(GlfwWindow& window, MasterChannel& channel,
                                     const TilePass& pass, const TileConfig& tile,
                                     const bool& paused)
    : pointer_(
          window,
          [&pass, &tile, &paused](double fx, double fy) -> std::optional<glm::vec2> {
              if (paused)
                  return std::nullopt;
              const auto p = framebufferToCanvas(pass.calibration(), tile, fx, fy);
              if (!p)
                  return std::nullopt;
              return glm::vec2((*p)[0], (*p)[1]);
          },
          [&channel](uint32_t contact, WindowPointer::State state, glm::vec2 at) {
              channel.pointer(contact, wireState(state), at.x, at.y);
          }) {}

} // namespace npr
