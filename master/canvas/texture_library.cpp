// TextureLibrary and captures.
#include "canvas/texture_library.h"

#include "canvas/buffer_stack.h"
#include "color/ryb.h"
#include "core/error.h"
#include "core/hash.h"
#include "image/builtin_textures.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace npr {

namespace {

/// The project's own textures, made once per process (their bytes never change).
const std::vector<Texture>& builtins(TextureKind kind) {
    static const std::vector<Texture> strokes = [] {
        std::vector<Texture> v;
        for (int i = 0; i < kBuiltinStrokeCount; ++i)
            v.push_back(makeTexture(makeBristleStroke(kStrokeTextureSide, i), TextureKind::Stroke,
                                    "bristle-" + std::to_string(i + 1)));
        return v;
    }();
    static const std::vector<Texture> images = [] {
        const char* names[] = {"leaf", "teapot"};
        std::vector<Texture> v;
        for (int i = 0; i < kBuiltinImageCount; ++i)
            v.push_back(makeTexture(makeImagePrimitive(kImageTextureSide, i), TextureKind::Image,
                                    names[i]));
        return v;
    }();
    return kind == TextureKind::Stroke ? strokes : images;
}

} // namespace

TextureLibrary::TextureLibrary()
    : strokes_(builtins(TextureKind::Stroke)), images_(builtins(TextureKind::Image)) {}

int TextureLibrary::builtinCount(TextureKind kind) {
    return kind == TextureKind::Stroke ? kBuiltinStrokeCount : kBuiltinImageCount;
}

int TextureLibrary::find(TextureKind kind, uint64_t hash) const {
    const auto& l = list(kind);
    const auto it =
        std::find_if(l.begin(), l.end(), [&](const Texture& t) { return t.hash == hash; });
    return it == l.end() ? -1 : int(it - l.begin());
}

int TextureLibrary::findByName(TextureKind kind, const std::string& name) const {
    const auto& l = list(kind);
    const auto it =
        std::find_if(l.begin(), l.end(), [&](const Texture& t) { return t.name == name; });
    return it == l.end() ? -1 : int(it - l.begin());
}

int TextureLibrary::add(Texture texture) {
    if (const int found = find(texture.kind, texture.hash); found >= 0)
        return found;
    const std::string base = texture.name.empty() ? "texture" : texture.name;
    texture.name = base;
    for (int n = 2; findByName(texture.kind, texture.name) >= 0; ++n)
        texture.name = base + " " + std::to_string(n);
    auto& l = texture.kind == TextureKind::Stroke ? strokes_ : images_;
    l.push_back(std::move(texture));
    ++version_;
    return int(l.size()) - 1;
}

int TextureLibrary::append(Texture texture) {
    auto& l = texture.kind == TextureKind::Stroke ? strokes_ : images_;
    l.push_back(std::move(texture));
    ++version_;
    return int(l.size()) - 1;
}

std::vector<TextureRef> userTextures(const TextureLibrary& library) {
    std::vector<TextureRef> refs;
    for (const TextureKind kind : {TextureKind::Stroke, TextureKind::Image}) {
        const auto& list = library.list(kind);
        for (size_t i = size_t(TextureLibrary::builtinCount(kind)); i < list.size(); ++i)
            refs.push_back({kind, uint32_t(i), list[i].name, list[i].hash});
    }
    return refs;
}

int addTextureFile(TextureLibrary& library, const std::string& name,
                   const std::filesystem::path& file, TextureKind kind) {
    try {
        return library.add(readTexture(file, kind, name));
    } catch (const InputError& e) {
        spdlog::error("{} texture \"{}\": {} (drawn as a plain square; the other textures are "
                      "loaded)",
                      toString(kind), name, e.what());
        return library.append(placeholderTexture(kind, name));
    }
}

int addDroppedTextures(TextureLibrary& library, const std::vector<std::filesystem::path>& files,
                       uint16_t& userTexture) {
    int added = 0;
    for (const auto& file : files) {
        try {
            const int index =
                library.add(readTexture(file, TextureKind::Stroke, file.stem().string()));
            userTexture = uint16_t(index);
            ++added;
            spdlog::info("texture \"{}\" from {} (stroke texture {})",
                         library.list(TextureKind::Stroke)[size_t(index)].name, file.string(),
                         index);
        } catch (const InputError& e) {
            spdlog::error("dropped file not used as a texture: {}", e.what());
        }
    }
    return added;
}

std::vector<std::string> TextureLibrary::names(TextureKind kind) const {
    std::vector<std::string> out;
    for (const Texture& t : list(kind))
        out.push_back(t.name);
    return out;
}

uint64_t TextureLibrary::contentHash() const {
    StateHasher h;
    for (const auto* l : {&strokes_, &images_}) {
        h.value(uint64_t(l->size()));
        for (const Texture& t : *l)
            h.value(t.hash);
    }
    return h.digest();
}

Image captureLuminance(const BufferStack& stack, float x0, float y0, float x1, float y1) {
    const BufferGeometry& g = stack.geometry();
    const auto cell = [&](float v, int limit) {
        return std::clamp(int(std::floor(v * g.scale)), 0, limit);
    };
    const int cx0 = cell(std::min(x0, x1), g.width), cx1 = cell(std::max(x0, x1), g.width);
    const int cy0 = cell(std::min(y0, y1), g.height), cy1 = cell(std::max(y0, y1), g.height);
    Image out;
    if (cx1 <= cx0 || cy1 <= cy0)
        return out;
    out.width = cx1 - cx0, out.height = cy1 - cy0, out.channels = 1;
    out.pixels.resize(size_t(out.width) * size_t(out.height));
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            const glm::vec3 rgb = rybToRgb(stack.colour.at(cx0 + x, cy0 + y));
            out.row(y)[x] =
                std::clamp(0.2126f * rgb.x + 0.7152f * rgb.y + 0.0722f * rgb.z, 0.0f, 1.0f);
        }
    return out;
}

Texture captureTexture(const BufferStack& stack, float x0, float y0, float x1, float y1,
                       std::string name) {
    const Image cut = captureLuminance(stack, x0, y0, x1, y1);
    if (cut.pixels.empty())
        return {};
    return makeTexture(cut, TextureKind::Stroke, std::move(name));
}

} // namespace npr
