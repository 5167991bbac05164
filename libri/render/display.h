// Display drivers: the frame buffer of a render written to image files through
// OpenImageIO (file, tiff, openexr, png; framebuffer when no window can open), with
// exposure, quantisation and dither. Outputs go to a temporary file in the same folder
// and are renamed when complete, so a failed run never leaves a partial image or
// destroys an earlier one.
#pragma once

#include "libri/render/hider.h"
#include "libshade/base/math.h"

#include <map>
#include <string>
#include <vector>

namespace ribbon {

// The channels a display mode names: "rgb", "rgba", "rgbz", "rgbaz", "a", "z", "az", or
// output variables ("N", "aov_diff", "Ci,Oi"...), with the type the shaders declare. An
// output variable named without a type takes its type from `declared` (DisplayChannel)
// when it is there.
bool parseDisplayMode(const std::string& mode, std::vector<OutputChannel>& channels, std::string& error,
                      const std::map<std::string, ParamType>* declared = nullptr);
// The channel type of an output declared with type `t` (inline in a display mode, or by
// DisplayChannel): a colour, a triple (point, vector, normal), else one float.
TypeCode outputChannelType(ParamType t);

// The dither of quantisation at raster pixel (x, y) for the channel-th channel of an
// output, in [0, 1): a hash, so an image does not depend on the order it was written in.
inline float ditherNoise(int x, int y, int channel) {
    return hashToUnit(hash64((uint64_t(uint32_t(x)) << 32) ^ uint64_t(uint32_t(y)) ^ (uint64_t(channel) << 56)));
}

// Writes every display of the options. Returns false (with messages) if one failed.
bool writeDisplays(const FrameBuffer& fb, const Camera& camera, const RenderOptions& options,
                   DiagnosticSink& diags, std::vector<std::string>* written = nullptr);

}  // namespace ribbon
