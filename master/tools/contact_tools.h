// ContactTools: turns contacts (touch, mouse, scripted) into tool dabs, many at once.
#pragma once

#include <glm/vec2.hpp>

#include <cstdint>
#include <unordered_map>

namespace npr {

class Canvas;
struct ToolSettings;

/// Each contact is owned by a user slot of the parameter buffer and paints with that user's
/// tool. A move dabs along the segment from the last position at a spacing of a quarter of the
/// radius (at least one buffer cell), so a fast stroke leaves no gaps; each dab knows the
/// contact's direction (follow orientation) and its travel this frame (follow motion). The line
/// tool instead puts a control point every canvas.lineSpacing along the path into the line
/// the contact began (a full line continues as a new one joined to it). The capture tool
/// dabs nothing: its lift makes a stroke texture of the rectangle the contact spanned.
class ContactTools {
  public:
    explicit ContactTools(Canvas& canvas) : canvas_(canvas) {}
    /// Contacts still down end their gesture (the canvas must outlive its tools).
    ~ContactTools();
    ContactTools(const ContactTools&) = delete;
    ContactTools& operator=(const ContactTools&) = delete;

    void down(uint32_t contact, glm::vec2 position, int user = 0);
    void move(uint32_t contact, glm::vec2 position);
    void up(uint32_t contact);
    size_t activeContacts() const { return contacts_.size(); }
    /// Dabs applied since construction (for stats).
    uint64_t dabCount() const { return dabs_; }

    struct Contact {
        int user = 0;
        glm::vec2 last{0};
        float carry = 0;    ///< distance travelled since the last dab (or line point)
        uint32_t line = 0;  ///< the line tool: the line this contact draws (0: none)
        glm::vec2 start{0}; ///< where it went down (the capture tool's first corner)
    };
    /// The contacts down now, by id (journal checkpoints), and their restoration.
    const std::unordered_map<uint32_t, Contact>& contacts() const { return contacts_; }
    void restore(std::unordered_map<uint32_t, Contact> contacts);

  private:
    void dab(const Contact& c, glm::vec2 at, glm::vec2 direction, glm::vec2 delta);
    void drawLine(Contact& c, glm::vec2 position, const ToolSettings& t);
    /// The capture tool's lift: the rectangle from where it went down to where it left.
    void capture(const Contact& c);

    Canvas& canvas_;
    std::unordered_map<uint32_t, Contact> contacts_;
    uint64_t dabs_ = 0;
};

} // namespace npr
