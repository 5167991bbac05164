// A TIFF writer of our own for the images a render writes most: scan-line strips, one
// sample type for every channel (8- or 16-bit unsigned, or 32-bit float), Adobe deflate
// compression through zlib (integer samples with the horizontal predictor), associated
// alpha, a data window inside a larger full image (crop windows), and the camera
// matrices of depth maps in the tags PRMan and OpenImageIO use (33306 world-to-camera,
// 33305 world-to-screen).
//
// It exists so that rendering to TIFF does not load OpenImageIO (whose 260 shared
// libraries cost 0.2 s at every process start); other formats go through the image
// module (libri/render/image_module.h).
#pragma once

#include <string>
#include <vector>

namespace ribbon {

struct TiffImage {
    enum class Type { UInt8, UInt16, Float };
    int width = 0, height = 0, channels = 0;
    Type type = Type::UInt8;
    // Interleaved, row 0 at the top: for UInt8 / UInt16, values already in 0..255 or
    // 0..65535 (they are rounded and clamped); for Float, as they are.
    const float* pixels = nullptr;
    int alphaChannel = -1;          // an associated-alpha channel, or -1
    // The data window's origin inside the full image, and the full image's size
    // (0: the data window is the whole image).
    int x = 0, y = 0, fullWidth = 0, fullHeight = 0;
    bool compress = true;
    const float* worldToCamera = nullptr;   // 16 floats, row-major, or null
    const float* worldToScreen = nullptr;
    std::string software = "Ribbon";
};

// Writes `image` to `path` (the caller handles temporary names). False with `error`
// saying why.
bool writeTiff(const TiffImage& image, const std::string& path, std::string& error);

}  // namespace ribbon
