// The interface on the canvas: palettes (several at once, one per user), their pie menus,
// sliders and layer panels. Every contact passes through it first: one that lands on a
// palette or an open menu is the interface's (a gesture), any other paints with the tool of
// the palette that owns it. The palette writes the parameter buffer and the layer list;
// tools only read them. Deterministic: the same contacts give the same state, so the journal
// records contacts and its replay goes through here again.
#pragma once

#include "interface/palette.h"
#include "interface/pie_menu.h"
#include "protocol/overlay.h"
#include "tools/source_image.h"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <unordered_map>
#include <vector>

namespace npr {
class Canvas;
class ContactTools;
} // namespace npr

namespace npr::ui {

/// Which palette's tool a painting contact uses.
enum class Ownership : uint8_t {
    Nearest,     ///< the palette nearest to where it touches down
    LastTouched, ///< the palette its source (device, window) touched last; the nearest before that
};

/// What an interface is made of, as configs, documents and checkpoints store it.
struct InterfaceState {
    Ownership ownership = Ownership::Nearest;
    std::vector<Palette> palettes;
    std::vector<std::string> strokeTextures{"bristle-1", "bristle-2", "bristle-3", "bristle-4"};
    std::vector<std::string> imageTextures{"leaf", "teapot"};
    /// The picture the menu's "process > picture" loads into a buffer (the config's
    /// sourceImage, with its blur); none: the menu says so in the log.
    std::string picture;
    float pictureBlur = 0.0f;
    bool operator==(const InterfaceState&) const = default;
};

nlohmann::json toJson(const InterfaceState& state);
/// Reads `j` over `state`, every problem into `errors` (prefixed by `where`).
void fromJson(const nlohmann::json& j, InterfaceState& state, std::vector<std::string>& errors,
              const std::string& where);
/// The same over a config already read, problems into `errors`.
void readInterfaceSection(const nlohmann::json& doc, int canvasWidth, int canvasHeight,
                          InterfaceState& state, std::vector<std::string>& errors);
/// One palette for one person at the bottom left of the canvas (desktop mode's default).
InterfaceState singlePalette(int canvasWidth, int canvasHeight);

class Interface {
  public:
    explicit Interface(Canvas& canvas, InterfaceState state = {});
    Interface(const Interface&) = delete;
    Interface& operator=(const Interface&) = delete;

    /// A loaded document replaces the canvas: gestures in progress are dropped.
    void setCanvas(Canvas& canvas);
    Canvas& canvas() { return *canvas_; }

    /// Adds a palette for `user` (0..7) at `centre`, turned by `angle`; returns its index.
    size_t addPalette(int user, glm::vec2 centre, float angle);
    const std::vector<Palette>& palettes() const { return state_.palettes; }
    const InterfaceState& state() const { return state_; }
    /// The open menu of palette i (closed when none is open).
    const PieMenu& menu(size_t i) const { return menus_[i]; }

    // Contacts, keyed by their source (journal numbering) and id. A contact that is not the
    // interface's goes on to `tools` with its owner's user slot (`user` when there is no palette).
    void down(ContactTools& tools, int source, uint32_t id, glm::vec2 p, int user = 0);
    void move(ContactTools& tools, int source, uint32_t id, glm::vec2 p);
    void up(ContactTools& tools, int source, uint32_t id);
    bool captured(int source, uint32_t id) const { return grabs_.count(key(source, id)) != 0; }
    /// The user slot a painting contact starting at `p` gets.
    int ownerOf(int source, glm::vec2 p, int fallback) const;

    /// The interface as shapes (palettes bottom to top, menus above, dragged paint on top).
    void buildOverlay(Overlay& out) const;
    /// Gestures carried out since construction (colour picks, mixes, menu choices, ...).
    uint64_t actions() const { return actions_; }

  private:
    struct Grab {
        enum Kind : uint8_t { Rim, Paint, Gradient, Slider, Menu, Button, Body } kind = Body;
        size_t palette = 0;
        PaletteHit hit;         ///< the part it went down on
        uint32_t blob = 0;      ///< Paint from a blob: its id (0: from a well or the swatch)
        glm::vec3 colour{0.0f}; ///< Paint: what it carries
        glm::vec2 start{0.0f}, last{0.0f};
        bool dragging = false;
    };
    static uint64_t key(int source, uint32_t id) { return uint64_t(uint32_t(source)) << 32 | id; }
    bool downOnInterface(uint64_t k, int source, glm::vec2 p);
    // The overlay's parts (interface_overlay.cpp).
    void drawPalette(Overlay& out, size_t palette) const;
    void drawLayerPanel(Overlay& out, const Palette& palette) const;
    void drawMenu(Overlay& out, const PieMenu& menu) const;
    void drawCarriedPaint(Overlay& out) const;
    void raise(size_t palette);
    void pick(size_t palette, glm::vec3 ryb);
    void setSlider(size_t palette, int slider, float t);
    void drop(const Grab& g, glm::vec2 p);
    void release(uint64_t key, const Grab& g, glm::vec2 p);
    void choose(size_t palette, const MenuItem& item);
    void layerAction(MenuAction action);
    void loadPicture(ImageTarget into);
    int layerRows() const;
    uint32_t layerAtRow(int row) const;
    int blobIndex(const Palette& p, uint32_t id) const;

    Canvas* canvas_;
    InterfaceState state_;
    MenuItem menuRoot_;
    uint64_t textureVersion_ = 0; ///< the canvas's textures the menus were built from
    /// Rebuilds the tool menu when the canvas has textures the menus do not list yet.
    void refreshMenu();
    std::vector<PieMenu> menus_; ///< one per palette
    std::vector<size_t> order_;  ///< palettes bottom to top (the last touched on top)
    std::unordered_map<uint64_t, Grab> grabs_;
    std::unordered_map<int, size_t> lastPalette_; ///< per source
    uint64_t actions_ = 0;
};

/// A contact through `ui` when there is an interface, straight to `tools` when not.
void routeDown(Interface* ui, ContactTools& tools, int source, uint32_t id, glm::vec2 p, int user);
void routeMove(Interface* ui, ContactTools& tools, int source, uint32_t id, glm::vec2 p);
void routeUp(Interface* ui, ContactTools& tools, int source, uint32_t id);

} // namespace npr::ui
