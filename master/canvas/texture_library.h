// TextureLibrary: the canvas's stroke and image textures by content, built-in ones first.
#pragma once

#include "image/texture.h"
#include "protocol/texture_messages.h"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace npr {

/// Primitives name a texture by its index among its kind's (a stroke's or a line's `texture`
/// among the strokes, an image primitive's among the images). The project's own textures
/// come first (bristle-1..4, leaf, teapot: the same bytes on every machine), then the
/// artists' in the order they were added. A texture is identified by the hash of its bytes:
/// adding one already there gives its index back, and documents, the journal and the render
/// nodes carry textures by that hash, not by a path.
class TextureLibrary {
  public:
    /// With the built-in textures.
    TextureLibrary();

    /// Adds a texture (or finds the one with its bytes) and returns its index among its kind.
    /// A texture with another's name but other bytes gets the name with " 2", " 3" ... after.
    int add(Texture texture);
    /// Adds a texture even when one has its bytes (a placeholder standing in for a file that
    /// could not be read: each keeps its own index).
    int append(Texture texture);
    int find(TextureKind kind, uint64_t hash) const;
    int findByName(TextureKind kind, const std::string& name) const;
    const std::vector<Texture>& list(TextureKind kind) const {
        return kind == TextureKind::Stroke ? strokes_ : images_;
    }
    /// The textures the project makes itself (never stored in documents: every build has them).
    static int builtinCount(TextureKind kind);
    /// Names, in index order, for the pie menus.
    std::vector<std::string> names(TextureKind kind) const;
    /// Moves each time a texture is added (menus and nodes follow it).
    uint64_t version() const { return version_; }
    /// The hash of every texture, in order (part of the canvas's hash).
    uint64_t contentHash() const;

  private:
    std::vector<Texture> strokes_, images_;
    uint64_t version_ = 0;
};

/// The artists' textures (after the built-in ones), as a scene lists them for the nodes.
std::vector<TextureRef> userTextures(const TextureLibrary& library);

/// Reads a picture file into the library as `kind`; one that cannot be read (or is too big) is
/// named in the log and a plain square stands in for it, so the indices after it stay what the
/// config or session says. Returns its index.
int addTextureFile(TextureLibrary& library, const std::string& name,
                   const std::filesystem::path& file, TextureKind kind);

/// Pictures dropped on a desktop window: each readable one joins the library as a stroke
/// texture and the last becomes `user`'s texture (the create and line tools use it at once);
/// one that cannot be read, or is too big, is named in the log and left out (nothing else
/// changes). Returns how many joined.
int addDroppedTextures(TextureLibrary& library, const std::vector<std::filesystem::path>& files,
                       uint16_t& userTexture);

/// A rectangle of the active layer's paint as a stroke texture: the colour buffer's cells
/// under the rectangle (canvas pixels, corners in any order) as RGB, their luminance
/// (0.2126 R + 0.7152 G + 0.0722 B) as the coverage, as in a mask (white covers, black is
/// clear), resampled to 256x256 by makeTexture. Empty when the rectangle holds no cell.
class BufferStack;
Texture captureTexture(const BufferStack& stack, float x0, float y0, float x1, float y1,
                       std::string name);
/// The same cells as an image (one channel of luminance), before resampling: what a capture
/// was cut from.
Image captureLuminance(const BufferStack& stack, float x0, float y0, float x1, float y1);

} // namespace npr
