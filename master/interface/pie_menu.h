// Pie menus: at most eight wedges a level, each wedge selectable as a whole (from the dead
// zone in the middle outward, past the menu's edge too), marking ahead: a stroke that leaves
// the menu through a wedge with a submenu opens it there and goes on choosing in it, so an
// artist who knows the way draws "down, then left" without waiting for anything to appear.
#pragma once

#include <glm/vec2.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace npr::ui {

/// What choosing a leaf does (the interface carries it out on its palette's user).
enum class MenuAction : uint8_t {
    None,
    Tool,        ///< arg: ToolKind
    SizeMode,    ///< the size tool with arg: SizeMode
    Orientation, ///< the orientation tool with arg: OrientationMode
    Motion,      ///< the motion tool with arg: MotionMode
    Create,      ///< the create tool with arg: PrimitiveKind, arg2: texture index
    Line,        ///< the line tool with arg2: stroke texture index
    AddLayer,
    RemoveLayer,
    LayerUp,
    LayerDown,
    NextLayer,
    ToggleLayerVisible,
    ToggleDim,
    LayerPanel,
    Process,      ///< arg: ToolKind (blur, sharpen, smear), arg2: ProcessBuffer
    LoadPicture,  ///< the interface's picture into arg: ImageTarget of the active layer
    ShowBuffer,   ///< arg: 0 the canvas alone, else 1 + BufferView laid over it
    ToggleDirect, ///< the palette's tools change primitives directly, or through the buffers
};

struct MenuItem {
    std::string label;
    MenuAction action = MenuAction::None;
    int arg = 0, arg2 = 0;
    std::vector<MenuItem> children; ///< a submenu when not empty (at most 8)
};

/// The tool menu: tools with their modes, create with kinds and textures, the tools that
/// process buffers (with the eraser, the picture into a buffer, the buffer view and direct
/// mode), layer operations.
/// Texture names fill the create submenus (at most eight each).
MenuItem toolMenu(const std::vector<std::string>& strokeTextures,
                  const std::vector<std::string>& imageTextures);

/// One open menu and the stroke choosing in it. Positions are canvas pixels; `angle` turns the
/// menu with its palette (wedge 0 points to the palette's top, the others follow clockwise).
class PieMenu {
  public:
    static constexpr float kInner =
        34.0f; ///< the dead zone: nothing is highlighted inside (palette units)
    static constexpr float kOuter = 150.0f; ///< the menu's edge (marking ahead goes deeper here)

    bool isOpen() const { return open_; }
    /// Opens `root` around `centre`, the contact `key` choosing in it from now on.
    void open(const MenuItem& root, glm::vec2 centre, float angle, float scale, uint64_t key);
    void close();

    /// A stroke of the choosing contact: highlights the wedge under it; crossing the edge in a
    /// wedge with a submenu opens the submenu centred there.
    void move(glm::vec2 p);
    /// The choosing contact lifts: a highlighted leaf is chosen (returned, the menu closes); a
    /// highlighted submenu opens around the lift point and waits; in the dead zone the menu
    /// waits for another touch.
    const MenuItem* up(glm::vec2 p);
    /// A new touch while the menu waits: inside (1.5 times the edge) it goes on choosing, and
    /// true; outside the menu closes (the touch is spent on closing it, and still true).
    bool down(glm::vec2 p, uint64_t key);

    uint64_t key() const { return key_; }
    glm::vec2 centre() const { return centre_; }
    float angle() const { return angle_; }
    float scale() const { return scale_; }
    float inner() const { return kInner * scale_; }
    float outer() const { return kOuter * scale_; }
    int highlighted() const { return highlighted_; }
    /// The level shown now.
    const MenuItem& level() const { return *level_; }
    /// Wedge under a point (canvas), or -1 in the dead zone.
    int wedgeAt(glm::vec2 p) const;
    /// Centre of wedge i's label (canvas) and the wedge's start angle and sweep for drawing
    /// (radians, canvas frame, clockwise from +x).
    glm::vec2 labelAt(int i) const;
    void wedgeSpan(int i, float& start, float& sweep) const;

  private:
    bool open_ = false;
    const MenuItem* root_ = nullptr;
    const MenuItem* level_ = nullptr;
    glm::vec2 centre_{0.0f};
    float angle_ = 0.0f, scale_ = 1.0f;
    uint64_t key_ = 0;
    int highlighted_ = -1;
};

} // namespace npr::ui
