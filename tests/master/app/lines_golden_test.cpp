// configs/sessions/lines.json: lines over the Figure 1 canvas, one texture captured from the
// paint and used at once, against its golden picture.
#include "app/render_canvas.h"
#include "render/golden_check.h"
#include "session/session_runner.h"

#include <gtest/gtest.h>

namespace npr {
namespace {

TEST(LinesSession, GoldenLinesOverFigure1WithACapturedTexture) {
    const Session session =
        loadSession(std::filesystem::path(NPR_SOURCE_DIR) / "configs/sessions/lines.json");
    Canvas canvas(session.canvas);
    SessionRunner runner(session, canvas);
    for (uint64_t f = 0; f < session.length; ++f) {
        runner.applyFrame(f);
        canvas.step();
    }
    size_t lines = 0;
    for (const auto& l : canvas.layers())
        lines += l->lines.size();
    EXPECT_GE(lines, 4u);
    // The capture made a stroke texture after the built-in ones, and lines drew with it.
    ASSERT_EQ(canvas.textures().list(TextureKind::Stroke).size(), 5u);
    EXPECT_EQ(canvas.textures().list(TextureKind::Stroke)[4].name, "capture-1");
    size_t captured = 0;
    for (const Line& l : canvas.findLayer(std::string("lines"))->lines.lines())
        captured += l.texture == 4;
    EXPECT_GE(captured, 2u);
    test::checkGolden("lines",
                      renderCanvasHeadless(canvas, 700, 525, {}, {}, session.backgroundImage));
}

} // namespace
} // namespace npr
