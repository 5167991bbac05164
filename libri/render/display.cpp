#include "libri/render/display.h"

#include "libri/render/dspy.h"
#include "libri/render/image_module.h"
#include "libshade/vm/vm_pvt.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>



#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

namespace ribbon {

TypeCode outputChannelType(ParamType t) {
    if (t == ParamType::Color) return TypeCode::Color;
    if (t == ParamType::Point || t == ParamType::Vector || t == ParamType::Normal) return TypeCode::Vector;
    return TypeCode::Float;
}

bool parseDisplayMode(const std::string& mode, std::vector<OutputChannel>& out, std::string& error,
                      const std::map<std::string, ParamType>* declared) {
    out.clear();
    auto color = [&] { out.push_back({"Ci", TypeCode::Color, 3}); };
    auto alpha = [&] { out.push_back({"a", TypeCode::Float, 1}); };
    auto depth = [&] { out.push_back({"z", TypeCode::Float, 1}); };
    if (mode == "rgb") color();
    else if (mode == "rgba") color(), alpha();
    else if (mode == "rgbz") color(), depth();
    else if (mode == "rgbaz") color(), alpha(), depth();
    else if (mode == "a") alpha();
    else if (mode == "z") depth();
    else if (mode == "az") alpha(), depth();
    else {
        // Output variables: "name" or "varying color name", comma-separated.
        size_t start = 0;
        while (start <= mode.size()) {
            size_t comma = mode.find(',', start);
            std::string item = mode.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
            start = comma == std::string::npos ? mode.size() + 1 : comma + 1;
            item.erase(0, item.find_first_not_of(" \t"));
            item.erase(item.find_last_not_of(" \t") + 1);
            if (item.empty()) continue;
            ParamDecl decl;
            std::string name, why;
            OutputChannel ch;
            if (item.find(' ') != std::string::npos) {
                if (!parseParamDecl(item, decl, name, why) || name.empty()) {
                    error = "display mode \"" + mode + "\": " + (why.empty() ? "no name in '" + item + "'" : why);
                    return false;
                }
                ch.name = name;
                ch.type = outputChannelType(decl.type);
            } else {
                ch.name = item;
                static const char* const triples[] = {"Ci", "Oi", "Cs", "Os", "N", "Ng", "P", "dPdu", "dPdv", "I"};
                ch.type = TypeCode::Float;
                for (const char* t : triples)
                    if (item == t) ch.type = TypeCode::Color;
                if (item == "rgb" || item == "rgba") {
                    error = "display mode \"" + mode + "\" mixes a standard mode with output variables";
                    return false;
                }
                if (item == "a" || item == "z") ch.type = TypeCode::Float;
                if (declared)
                    if (auto it = declared->find(item); it != declared->end()) ch.type = outputChannelType(it->second);
            }
            ch.components = floatsPerValue(ch.type);
            out.push_back(ch);
        }
        if (out.empty()) {
            error = "empty display mode";
            return false;
        }
    }
    return true;
}

namespace {

// "zfile" and "shadow": the depth of the whole frame (pixels outside the crop window
// and pixels that saw nothing hold the largest float), with the camera's world-to-camera
// and world-to-screen matrices. A zfile is a float TIFF (OpenEXR if so named) for
// MakeShadow / txmake -shadow; "shadow" writes the finished shadow map at once.
bool writeDepthDisplay(const FrameBuffer& fb, const Camera& camera, const OutputDisplay& d, const std::string& driver,
                       DiagnosticSink& diags, std::vector<std::string>* written) {
    const FrameBuffer::Channel* zc = fb.find("z");
    if (!zc) {
        diags.error({}, "display \"" + d.name + "\": the render has no depth for the " + driver + " driver");
        return false;
    }
    const int w = camera.xres, h = camera.yres;
    std::vector<float> depth(size_t(w) * size_t(h), std::numeric_limits<float>::max());
    for (int y = std::max(fb.y0, 0); y < std::min(fb.y0 + fb.height, h); ++y)
        for (int x = std::max(fb.x0, 0); x < std::min(fb.x0 + fb.width, w); ++x)
            depth[size_t(y) * size_t(w) + size_t(x)] = fb.pixel(x, y)[zc->offset];
    Matrix4 w2c = camera.worldToCamera.empty() ? Matrix4() : camera.worldToCamera[0];
    Matrix4 w2s = camera.worldToScreen();
    std::string file = d.name;
    bool exr = file.size() > 4 && file.compare(file.size() - 4, 4, ".exr") == 0;
    if (driver == "shadow") {
        TextureMakeOptions o;
        for (const auto& p : d.params)
            if (p.name == Symbol("compression") && !p.strings.empty()) o.compression = p.strings[0];
        ShadowMapFace face;
        face.width = w;
        face.height = h;
        face.depth = depth.data();
        face.worldToCamera = w2c;
        face.worldToScreen = w2s;
        ImageModule* module = imageModule(diags);
        if (!module || !module->writeShadowMap({face}, file, o, diags)) return false;
        if (written) written->push_back(file);
        return true;
    }
    ImageData im;
    im.width = w, im.height = h;
    im.channels = {"z"};
    im.zChannel = 0;
    im.type = ImageData::Type::Float;
    im.pixels = depth.data();
    im.compression = "zip";
    im.worldToCamera = w2c.data();
    im.worldToScreen = w2s.data();
    std::string error;
    if (!writeImageFile(im, file, exr ? "openexr" : "tiff", error, diags)) {
        diags.error({}, "display \"" + d.name + "\": writing the zfile \"" + file + "\" failed: " + error);
        return false;
    }
    if (written) written->push_back(file);
    return true;
}

// The string value of display parameter `name`, or "".
std::string stringParam(const OutputDisplay& d, const char* name) {
    const Param* p = d.params.find(name);
    return p && !p->strings.empty() ? p->strings[0] : std::string();
}

// The frame buffer display `d` shows: `fb` itself, or, when an exposure or a colour
// transform applies, a copy in `storage` with them applied to Ci (times the gain, to
// the power 1 / gamma, then through the transform). Null, with a message, when the
// transform cannot be made.
const FrameBuffer* displayedBuffer(const FrameBuffer& fb, const RenderOptions& options, const OutputDisplay& d,
                                   FrameBuffer& storage, DiagnosticSink& diags) {
    const FrameBuffer::Channel* ci = nullptr;
    for (const auto& ch : d.channels)
        if (ch.name == "Ci") ci = fb.find("Ci");
    ColorTransform transform;
    transform.to = stringParam(d, "colorspace");
    std::string view = stringParam(d, "view");
    transform.display = view.substr(0, view.find('/'));
    if (view.find('/') != std::string::npos) transform.view = view.substr(view.find('/') + 1);
    transform.config = stringParam(d, "colorconfig");
    const bool convert = !transform.to.empty() || !transform.display.empty();
    if (!ci || (options.exposureGain == 1 && options.exposureGamma == 1 && !convert)) return &fb;
    if (!transform.to.empty() && !transform.display.empty()) {
        diags.error(d.loc, "Display \"" + d.name + "\": give \"colorspace\" or \"view\", not both");
        return nullptr;
    }
    storage = fb;
    const size_t count = size_t(fb.width) * size_t(fb.height);
    const float invGamma = options.exposureGamma > 0 ? 1.0f / options.exposureGamma : 1.0f;
    std::vector<float> rgb(count * 3);
    const FrameBuffer::Channel* alpha = fb.find("a");
    for (size_t i = 0; i < count; ++i) {
        float* px = storage.data.data() + i * size_t(fb.stride);
        // A colour transform sees colours, not premultiplied values: divided by a
        // partial alpha first, multiplied again after.
        float a = convert && alpha ? px[alpha->offset] : 1.0f;
        for (int k = 0; k < 3; ++k) {
            float v = px[ci->offset + k] * options.exposureGain;
            if (invGamma != 1.0f) v = v > 0 ? std::pow(v, invGamma) : 0.0f;
            rgb[3 * i + size_t(k)] = a > 0 && a < 1 ? v / a : v;
        }
    }
    if (convert) {
        ImageModule* module = imageModule(diags);
        std::string error;
        if (!module) return nullptr;
        if (!module->convertColors(rgb.data(), count, 3, transform, error)) {
            diags.error(d.loc, "Display \"" + d.name + "\": " + error);
            return nullptr;
        }
    }
    for (size_t i = 0; i < count; ++i) {
        float* px = storage.data.data() + i * size_t(fb.stride);
        float a = convert && alpha ? px[alpha->offset] : 1.0f;
        for (int k = 0; k < 3; ++k) px[ci->offset + k] = rgb[3 * i + size_t(k)] * (a > 0 && a < 1 ? a : 1.0f);
    }
    return &storage;
}

std::string extensionFor(const std::string& driver) {
    if (driver == "openexr" || driver == "exr") return "exr";
    if (driver == "png") return "png";
    return "tif";
}

}  // namespace

bool writeDisplays(const FrameBuffer& fb, const Camera& camera, const RenderOptions& options,
                   DiagnosticSink& diags, std::vector<std::string>* written) {
    bool ok = true;
    FrameBuffer storage;
    for (const OutputDisplay& d : options.displays) {
        std::string driver = d.driver;
        std::string file = d.name;
        const FrameBuffer* shown = displayedBuffer(fb, options, d, storage, diags);
        if (!shown) {
            ok = false;
            continue;
        }
        if (isRegisteredDisplayDriver(driver)) {
            ok = writeDriverDisplay(*shown, camera, options, d, diags) && ok;
            continue;
        }
        if (driver == "framebuffer" || driver == "it" || driver == "x11") {
            diags.info({}, "display \"" + d.name + "\": no window can open here (driver \"" + driver +
                               "\"); the image is written to the file \"" + d.name + "\" instead");
            driver = "file";
        }
        static const char* const known[] = {"file", "tiff", "openexr", "exr", "png", "zfile", "shadow"};
        bool isKnown = false;
        for (const char* k : known) isKnown = isKnown || driver == k;
        if (!isKnown) {
            // A display driver DSO (ndspy.h).
            ok = writeDriverDisplay(*shown, camera, options, d, diags) && ok;
            continue;
        }
        if (driver == "zfile" || driver == "shadow") {
            ok = writeDepthDisplay(fb, camera, d, driver, diags, written) && ok;
            continue;
        }
        // The file format follows the driver; "file" and "tiff" write TIFF unless the
        // name says otherwise (then its extension picks the format).
        std::string ext = file.substr(file.find_last_of('.') + 1);
        if (file.find('.') == std::string::npos) {
            ext = extensionFor(driver);
            file += "." + ext;
        }
        if (driver == "openexr" || driver == "exr") ext = "exr";
        // Channels and their floats.
        std::vector<std::pair<const FrameBuffer::Channel*, int>> picks;   // channel, component
        std::vector<std::string> names;
        for (const auto& ch : d.channels) {
            const FrameBuffer::Channel* c = fb.find(ch.name);
            if (!c) continue;
            for (int k = 0; k < c->components; ++k) {
                picks.push_back({c, k});
                if (ch.name == "Ci") names.push_back(k == 0 ? "R" : k == 1 ? "G" : "B");
                else if (ch.name == "a") names.push_back("A");
                else if (ch.name == "z") names.push_back("Z");
                else names.push_back(c->components == 1 ? ch.name : ch.name + "." + "xyz"[k]);
            }
        }
        int nc = int(picks.size());
        if (nc == 0) {
            diags.error({}, "display \"" + d.name + "\": mode \"" + d.mode + "\" selects no channel");
            ok = false;
            continue;
        }
        // Quantisation: the display's own, else Quantize "rgba" for colour channels; depth
        // and float output variables are not quantised.
        float one = d.quantizeSet ? d.quantize[0] : options.quantizeOne;
        float qmin = d.quantizeSet ? d.quantize[1] : options.quantizeMin;
        float qmax = d.quantizeSet ? d.quantize[2] : options.quantizeMax;
        float dither = d.quantizeSet ? d.dither : options.ditherAmplitude;
        bool onlyStandard = true;
        for (const auto& ch : d.channels) onlyStandard = onlyStandard && (ch.name == "Ci" || ch.name == "a");
        bool quantize = one > 0 && onlyStandard && driver != "zfile" && driver != "shadow" && ext != "exr";
        ImageData::Type format = quantize ? (qmax <= 255 ? ImageData::Type::UInt8 : ImageData::Type::UInt16)
                                          : (ext == "exr" ? ImageData::Type::Half : ImageData::Type::Float);
        if (ext == "png" && !quantize) format = ImageData::Type::UInt16;
        if (driver == "zfile" || driver == "shadow" || (ext == "exr" && d.mode == "z")) format = ImageData::Type::Float;
        int w = fb.width, h = fb.height;
        // Not zeroed first: every value is written below, by the threads that fill it.
        std::unique_ptr<float[]> pixels(new float[size_t(w) * size_t(h) * size_t(nc)]);
        std::vector<int> offsets;   // of the picked values in a frame buffer pixel
        for (const auto& [ch, k] : picks) offsets.push_back(ch->offset + k);
        tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
            for (int y = rows.begin(); y < rows.end(); ++y) {
                const float* src = shown->pixel(fb.x0, fb.y0 + y);
                float* dst = &pixels[size_t(y) * size_t(w) * size_t(nc)];
                for (int x = 0; x < w; ++x, src += fb.stride, dst += nc)
                    for (int c = 0; c < nc; ++c) {
                        float v = src[offsets[size_t(c)]];
                        // round(v * one + dither * (random in [-1, 1))), clamped; ImageData
                        // takes integer types as 0..255 or 0..65535.
                        if (quantize)
                            v = roundClamped(v * one + dither * (2 * ditherNoise(fb.x0 + x, fb.y0 + y, c) - 1), qmin, qmax);
                        dst[c] = v;
                    }
            }
        });
        ImageData im;
        im.width = w, im.height = h;
        im.channels = names;
        for (int c = 0; c < nc; ++c) {
            if (names[size_t(c)] == "A") im.alphaChannel = c;
            if (names[size_t(c)] == "Z") im.zChannel = c;
        }
        im.type = format;
        im.pixels = pixels.get();
        im.x = fb.x0, im.y = fb.y0, im.fullWidth = camera.xres, im.fullHeight = camera.yres;
        im.pixelAspect = camera.pixelAspect;
        for (const auto& p : d.params)
            if (p.name == Symbol("compression") && !p.strings.empty()) im.compression = p.strings[0];
        std::string error;
        if (!writeImageFile(im, file, ext == "exr" ? "openexr" : ext == "png" ? "png" : "", error, diags)) {
            diags.error({}, "display \"" + d.name + "\": writing \"" + file + "\" failed: " + error);
            ok = false;
            continue;
        }
        if (written) written->push_back(file);
    }
    return ok;
}

}  // namespace ribbon
