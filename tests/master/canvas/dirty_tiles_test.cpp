// The stack's list of dirty tiles: the bounds of the cells marked in each, and which buffers
// marked it (the byte the step reads instead of each buffer's flag).
#include "canvas/batch_sampler.h"
#include "canvas/buffer_stack.h"

#include <gtest/gtest.h>

#include <vector>

namespace npr {
namespace {

TEST(DirtyCells, EachTileKeepsTheBoundsOfTheCellsMarkedGrownByOne) {
    BufferStack s(BufferGeometry::make(200, 100, 1.0f)); // 13 x 7 tiles of 16 cells
    const auto expectCells = [&](int tile, TileCells want) {
        const TileCells c = s.dirtyCells(tile);
        EXPECT_TRUE(s.tileDirty(tile)) << "tile " << tile;
        EXPECT_EQ(std::vector<int>({c.x0, c.y0, c.x1, c.y1}),
                  std::vector<int>({want.x0, want.y0, want.x1, want.y1}))
            << "tile " << tile;
    };
    // Cells 20..33 x 5..9, grown to 19..34 x 4..10: tiles 1 and 2 of the first row.
    s.colour.markDirtyCells(20, 5, 33, 9);
    expectCells(1, {3, 4, 15, 10});
    expectCells(2, {0, 4, 2, 10});
    EXPECT_EQ(s.dirtyTiles().size(), 2u);
    // Another buffer's mark in tile 2 widens its bounds to cover both.
    s.size.markDirtyCells(44, 0, 45, 1);
    expectCells(2, {0, 0, 14, 10});
    // At the buffer's far corner the grown cells stop at its edge.
    s.shape.markDirtyCells(199, 99, 199, 99);
    expectCells(6 * 13 + 12, {6, 2, 7, 3});
    // A tile marked whole (undo's restore) is whole, whatever was marked in it before.
    s.orientation.markTileDirty(1);
    EXPECT_TRUE(s.dirtyCells(1).whole());
    // After a step's end a tile starts again from what is marked next.
    s.finishStep();
    EXPECT_FALSE(s.tileDirty(2));
    s.colour.markDirtyCells(40, 8, 40, 8);
    expectCells(2, {7, 7, 9, 9});
}

TEST(DirtyCells, ATilesMarksNameTheBuffersThatMarkedItAndNoOthers) {
    BufferStack s(BufferGeometry::make(200, 100, 1.0f)); // 13 x 7 tiles of 16 cells
    DirectBuffers& direct = s.makeDirect();
    // The buffers that mark each tile's bit, as the step reads them: by the field they set.
    const auto flags = [&](int t) {
        return uint8_t(
            (s.colour.tileDirty(t) ? kMarkColour : 0) | (s.size.tileDirty(t) ? kMarkSize : 0) |
            (s.orientation.tileDirty(t) ? kMarkOrientation : 0) |
            (s.shape.tileDirty(t) ? kMarkShape : 0) | (s.motion.tileDirty(t) ? kMarkMotion : 0) |
            (s.erase.tileDirty(t) ? kMarkErase : 0) | (direct.tileDirty(t) ? kMarkDirect : 0));
    };
    const auto expectMarks = [&](std::initializer_list<std::pair<int, uint8_t>> want) {
        for (int t = 0; t < s.geometry().tileCount(); ++t) {
            uint8_t expected = 0;
            for (const auto& [tile, marks] : want)
                expected = tile == t ? marks : expected;
            EXPECT_EQ(int(s.marks(t)), int(expected)) << "tile " << t;
            EXPECT_EQ(int(s.marks(t)), int(flags(t))) << "tile " << t;
        }
    };
    s.colour.markDirtyCells(20, 5, 20, 5);  // tile 1
    s.erase.markDirtyCells(22, 5, 22, 5);   // tile 1
    s.shape.markDirtyCells(40, 40, 40, 40); // tile 2 * 13 + 2
    direct.size.markDirtyCells(40, 40, 40, 40);
    s.motion.markTileDirty(5);
    s.orientation.markTileDirty(5);
    s.size.markDirtyCells(199, 99, 199, 99); // the last tile
    expectMarks({{1, kMarkColour | kMarkErase},
                 {28, kMarkShape | kMarkDirect},
                 {5, kMarkMotion | kMarkOrientation},
                 {6 * 13 + 12, kMarkSize}});
    EXPECT_EQ(dirtyFields(s, 1), kFieldColour);
    // A step's end clears every buffer's flag with the marks (instantaneous ones zeroed).
    s.erase.at(22, 5) = Half(0.5f);
    s.finishStep();
    expectMarks({});
    EXPECT_EQ(float(s.erase.at(22, 5)), 0.0f);
    s.markAllDirty();
    EXPECT_EQ(dirtyFields(s, 40), kSampledFields);
    EXPECT_EQ(int(s.marks(40)), int(flags(40)));
}

} // namespace
} // namespace npr
