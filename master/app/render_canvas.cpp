// Canvas to RenderLayers, and the headless render.
#include "app/render_canvas.h"

#include "core/error.h"
#include "render/headless_egl.h"

#include <spdlog/spdlog.h>

#include <utility>

namespace npr {

CanvasRenderScene::CanvasRenderScene(const Canvas& canvas) {
    const ParameterBuffer& params = canvas.parameters();
    records_.reserve(canvas.layers().size());
    for (const auto& layer : canvas.layers()) {
        records_.push_back(layer->primitives.liveRecords());
        RenderLayer r;
        r.primitives = records_.back();
        r.lines = std::as_const(layer->lines).lines();
        r.visible = layer->visible;
        const bool active = canvas.hasActiveLayer() && canvas.activeLayer().id == layer->id;
        r.opacity = params.dimInactiveLayers && !active ? params.inactiveLayerOpacity : 1.0f;
        layers_.push_back(r);
    }
}

void syncTextures(Renderer& renderer, const TextureLibrary& library) {
    for (const TextureKind kind : {TextureKind::Stroke, TextureKind::Image}) {
        const auto& all = library.list(kind);
        const int have = kind == TextureKind::Stroke ? renderer.strokeTextureCount()
                                                     : renderer.imageTextureCount();
        // One the renderer holds under an index that is another's now (another document
        // opened) is replaced.
        for (size_t i = size_t(TextureLibrary::builtinCount(kind)); i < all.size() && int(i) < have;
             ++i)
            if (const Texture* t = renderer.texture(kind, int(i)); !t || t->hash != all[i].hash)
                renderer.replaceTexture(int(i), all[i]);
        for (size_t i = size_t(have); i < all.size(); ++i)
            renderer.addTexture(all[i]);
    }
}

Image renderCanvasHeadless(const Canvas& canvas, int width, int height,
                           const NamedTextures& strokes, const NamedTextures& images,
                           const std::filesystem::path& backgroundImage) {
    HeadlessEgl context(width, height);
    Renderer renderer;
    for (const auto& [name, file] : strokes)
        renderer.addTextureFile(name, file, true);
    for (const auto& [name, file] : images)
        renderer.addTextureFile(name, file, false);
    syncTextures(renderer, canvas.textures());
    if (!backgroundImage.empty())
        renderer.setBackgroundImage(readImage(backgroundImage), float(canvas.config().width),
                                    float(canvas.config().height));
    const CanvasRenderScene scene(canvas);
    const RenderView view{0, 0, float(canvas.config().width), float(canvas.config().height)};
    renderer.draw(scene.layers(), view, width, height, canvas.parameters().background);
    return renderer.readPixels(width, height);
}

} // namespace npr
