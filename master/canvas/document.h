// Documents: a saved canvas is a folder of document.json, and per layer one EXR, one primitive
// table and (version 2 on) one line table.
#pragma once

#include "canvas/canvas.h"

#include <filesystem>
#include <memory>

namespace npr {

/// 2: lines (a line table per layer, canvas.lineSpacing). Version 1 documents still open.
inline constexpr int kDocumentVersion = 2;

/// Writes the canvas into `dir` (created if needed). The folder is written beside the target
/// and swapped in at the end, so a failed save leaves an existing document as it was.
/// Throws InputError naming the file that could not be written.
void saveDocument(const Canvas& canvas, const std::filesystem::path& dir);

/// Reads a document into a new canvas; the caller swaps it in, so an open canvas is untouched
/// when loading fails. Throws InputError naming the file and the problem (missing, truncated,
/// corrupt, foreign, or inconsistent with document.json). `spillDir` as in CanvasConfig.
std::unique_ptr<Canvas> loadDocument(const std::filesystem::path& dir,
                                     const std::filesystem::path& spillDir = {});

nlohmann::json toJson(const LayerDefaults& defaults);
void fromJson(const nlohmann::json& j, LayerDefaults& defaults, std::vector<std::string>& errors,
              const std::string& where);

} // namespace npr
