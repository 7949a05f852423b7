// MPCDI 2.0 (VESA Multiple Projection Common Data Interchange): a .mpcdi zip holding
// mpcdi.xml, a PFM geometry warp per region and PNG alpha and beta maps. Profiles 2d, 3d,
// a3 and sl are read and written; a strict read refuses any violation of the standard, a
// lenient read takes real files from other tools (SGCT's among them) with the violations
// listed as warnings.
#pragma once

#include "calibration/pfm.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace npr::calib {

/// A named list of numbers in document order (a frustum, a coordinate frame).
using Values = std::vector<std::pair<std::string, double>>;

struct MpcdiRegion {
    std::string id;
    double x = 0, y = 0, xSize = 1, ySize = 1; ///< fractions of the buffer
    int xResolution = 0, yResolution = 0;      ///< the projector's pixels
    Values frustum, coordinateFrame;           ///< 3d, a3, sl
    std::optional<double> decodeGamma, encodeGamma;
};

struct MpcdiBuffer {
    std::string id;
    int xResolution = 0, yResolution = 0;
    std::vector<MpcdiRegion> regions;
};

enum class WarpValues { Auto, Region, Buffer, Offset }; ///< what a 2d warp's numbers mean

struct MpcdiWarp {
    std::string path;
    WarpValues values = WarpValues::Region; ///< 2d: region coordinates (the standard), or as a
                                            ///< lenient read found them
    std::string interpolation = "linear";   ///< linear or cubic
    FloatMap map;                           ///< rows top first
};

/// An alpha or beta map as stored: values 0..1 after the embedded gamma is undone (alpha:
/// value = stored^gammaEmbedded).
struct MpcdiMap {
    std::string path;
    int bitDepth = 8, componentDepth = 1;
    double gammaEmbedded = 1.0;
    int width = 0, height = 0;
    std::vector<float> values; ///< componentDepth per texel, rows top first
};

struct MpcdiFileset {
    std::string region;
    std::optional<MpcdiWarp> warp;
    std::optional<MpcdiMap> alpha, beta;
    std::optional<MpcdiWarp> distortion; ///< a3 and sl distortion map
};

struct MpcdiDocument {
    std::string profile = "2d"; ///< 2d, 3d, a3, sl
    int geometryLevel = 1;
    int colorLevel = 0; ///< 0 when absent or unreadable
    std::string version = "2.0", date;
    std::vector<MpcdiBuffer> buffers;
    std::vector<MpcdiFileset> filesets;
    std::string xmlMember = "mpcdi.xml";
    std::vector<std::string> violations; ///< what does not follow the standard (empty: conformant)
    std::vector<std::string> notes;      ///< how a lenient read interpreted what it found

    const MpcdiRegion* region(const std::string& id) const;
    const MpcdiFileset* fileset(const std::string& region) const;
};

struct MpcdiReadOptions {
    bool strict = true;
    RowOrder pfmRowOrder = RowOrder::BottomToTop;
    WarpValues warpValues =
        WarpValues::Auto; ///< lenient reads: auto-detect buffer-wide and offset warps
};

/// Reads a .mpcdi file. Strict: InputError listing every violation. Lenient: violations land in
/// the document; only what cannot be read at all (not a zip, no XML, broken PFM or PNG, a map
/// of the wrong size) is an InputError. Every error names the file.
MpcdiDocument readMpcdi(const std::filesystem::path& file, const MpcdiReadOptions& options = {});
/// The same from bytes in memory (`source` names them in errors).
MpcdiDocument readMpcdi(std::vector<uint8_t> bytes, const std::string& source,
                        const MpcdiReadOptions& options = {});
/// Parses an mpcdi.xml alone (structure and attributes; no member files are read).
MpcdiDocument parseMpcdiXml(std::span<const uint8_t> xml, const std::string& source, bool strict);

/// Writes a conformant .mpcdi (mpcdi.xml, PFM warps bottom-to-top little endian, PNG maps)
/// atomically. Throws InputError naming the file.
void writeMpcdi(const std::filesystem::path& file, const MpcdiDocument& document);

/// The `npr-calibrate inspect` summary: profile, levels, regions, warp and map sizes, violations.
std::string inspectJson(const MpcdiDocument& document);

} // namespace npr::calib
