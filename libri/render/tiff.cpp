#include "libri/render/tiff.h"

#include "libshade/base/math.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>

namespace ribbon {

namespace {

enum FieldType : uint16_t { Ascii = 2, Short = 3, Long = 4, Rational = 5, Float = 11 };

struct Entry {
    uint16_t tag;
    FieldType type;
    uint32_t count;
    std::vector<uint8_t> bytes;   // the value, little-endian; inline when at most 4 bytes
};

void put16(std::vector<uint8_t>& b, uint16_t v) { b.push_back(uint8_t(v)), b.push_back(uint8_t(v >> 8)); }
void put32(std::vector<uint8_t>& b, uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(uint8_t(v >> (8 * i)));
}

Entry shorts(uint16_t tag, const std::vector<uint16_t>& v) {
    Entry e{tag, Short, uint32_t(v.size()), {}};
    for (uint16_t x : v) put16(e.bytes, x);
    return e;
}
Entry longs(uint16_t tag, const std::vector<uint32_t>& v) {
    Entry e{tag, Long, uint32_t(v.size()), {}};
    for (uint32_t x : v) put32(e.bytes, x);
    return e;
}
Entry rational(uint16_t tag, uint32_t num, uint32_t den) {
    Entry e{tag, Rational, 1, {}};
    put32(e.bytes, num), put32(e.bytes, den);
    return e;
}
Entry floats(uint16_t tag, const float* v, int n) {
    Entry e{tag, Float, uint32_t(n), {}};
    for (int i = 0; i < n; ++i) {
        uint32_t bits;
        std::memcpy(&bits, &v[i], 4);
        put32(e.bytes, bits);
    }
    return e;
}
Entry ascii(uint16_t tag, const std::string& s) {
    Entry e{tag, Ascii, uint32_t(s.size() + 1), std::vector<uint8_t>(s.begin(), s.end())};
    e.bytes.push_back(0);
    return e;
}

struct FileCloser {
    void operator()(FILE* f) const {
        if (f) std::fclose(f);
    }
};

}  // namespace

bool writeTiff(const TiffImage& im, const std::string& path, std::string& error) {
    if (im.width <= 0 || im.height <= 0 || im.channels <= 0 || !im.pixels) {
        error = "no pixels to write";
        return false;
    }
    std::unique_ptr<FILE, FileCloser> f(std::fopen(path.c_str(), "wb"));
    if (!f) {
        error = std::string("cannot create the file: ") + std::strerror(errno);
        return false;
    }
    const int bytesPerSample = im.type == TiffImage::Type::UInt8 ? 1 : im.type == TiffImage::Type::UInt16 ? 2 : 4;
    const size_t rowBytes = size_t(im.width) * size_t(im.channels) * size_t(bytesPerSample);
    const int rowsPerStrip = int(std::max<size_t>(1, std::min<size_t>(size_t(im.height), 65536 / rowBytes)));
    const int strips = (im.height + rowsPerStrip - 1) / rowsPerStrip;

    bool good = true;
    auto write = [&](const void* data, size_t n) { good = good && std::fwrite(data, 1, n, f.get()) == n; };
    uint64_t at = 8;   // the file offset of the next byte written
    // Header: little-endian, the first IFD's offset patched at the end.
    const uint8_t header[8] = {'I', 'I', 42, 0, 0, 0, 0, 0};
    write(header, 8);

    // Strips are converted (and compressed) in parallel, then written in order.
    const bool predict = im.compress && im.type != TiffImage::Type::Float;
    std::vector<std::vector<uint8_t>> packedStrips(static_cast<size_t>(strips));
    std::atomic<bool> compressed{true};
    tbb::parallel_for(tbb::blocked_range<int>(0, strips), [&](const tbb::blocked_range<int>& range) {
        std::vector<uint8_t> raw(rowBytes * size_t(rowsPerStrip));
        for (int s = range.begin(); s < range.end(); ++s) {
            int y0 = s * rowsPerStrip, rows = std::min(rowsPerStrip, im.height - y0);
            size_t values = size_t(rows) * size_t(im.width) * size_t(im.channels);
            const float* src = im.pixels + size_t(y0) * size_t(im.width) * size_t(im.channels);
            for (size_t i = 0; i < values; ++i) {
                float v = src[i];
                if (im.type == TiffImage::Type::UInt8) {
                    raw[i] = uint8_t(roundClamped(v, 0.0f, 255.0f));
                } else if (im.type == TiffImage::Type::UInt16) {
                    uint16_t q = uint16_t(roundClamped(v, 0.0f, 65535.0f));
                    std::memcpy(&raw[2 * i], &q, 2);
                } else {
                    std::memcpy(&raw[4 * i], &v, 4);
                }
            }
            size_t n = values * size_t(bytesPerSample);
            if (predict) {
                // Horizontal differencing (TIFF predictor 2): each integer sample minus the
                // one of the same channel to its left, modulo 2^bits, from the right end.
                const size_t row = size_t(im.width) * size_t(im.channels), ch = size_t(im.channels);
                for (int y = 0; y < rows; ++y) {
                    if (bytesPerSample == 1) {
                        uint8_t* p = &raw[size_t(y) * row];
                        for (size_t i = row - 1; i >= ch; --i) p[i] = uint8_t(p[i] - p[i - ch]);
                    } else {
                        uint8_t* p = &raw[2 * size_t(y) * row];
                        for (size_t i = row - 1; i >= ch; --i) {
                            uint16_t a, b;
                            std::memcpy(&a, &p[2 * i], 2), std::memcpy(&b, &p[2 * (i - ch)], 2);
                            a = uint16_t(a - b);
                            std::memcpy(&p[2 * i], &a, 2);
                        }
                    }
                }
            }
            std::vector<uint8_t>& out = packedStrips[size_t(s)];
            if (!im.compress) {
                out.assign(raw.begin(), raw.begin() + std::ptrdiff_t(n));
                continue;
            }
            out.resize(compressBound(uLong(n)));
            uLongf len = uLongf(out.size());
            // Level 1: the fastest; with the predictor the files are still smaller than
            // level 4 gave without it.
            if (compress2(out.data(), &len, raw.data(), uLong(n), 1) != Z_OK) compressed = false;
            out.resize(len);
        }
    });
    if (!compressed) {
        error = "compression failed";
        return false;
    }
    std::vector<uint32_t> offsets, counts;
    for (const std::vector<uint8_t>& strip : packedStrips) {
        if (at + strip.size() > UINT32_MAX) {
            error = "the image is too large for a TIFF file (4 GB)";
            return false;
        }
        offsets.push_back(uint32_t(at)), counts.push_back(uint32_t(strip.size()));
        write(strip.data(), strip.size());
        at += strip.size();
    }

    // The directory, in ascending tag order.
    const bool rgb = im.channels >= 3;
    const int colours = rgb ? 3 : 1;
    std::vector<Entry> entries;
    entries.push_back(longs(256, {uint32_t(im.width)}));
    entries.push_back(longs(257, {uint32_t(im.height)}));
    entries.push_back(shorts(258, std::vector<uint16_t>(size_t(im.channels), uint16_t(8 * bytesPerSample))));
    entries.push_back(shorts(259, {uint16_t(im.compress ? 8 : 1)}));
    entries.push_back(shorts(262, {uint16_t(rgb ? 2 : 1)}));
    entries.push_back(longs(273, offsets));
    entries.push_back(shorts(277, {uint16_t(im.channels)}));
    entries.push_back(longs(278, {uint32_t(rowsPerStrip)}));
    entries.push_back(longs(279, counts));
    entries.push_back(rational(282, 72, 1));
    entries.push_back(rational(283, 72, 1));
    entries.push_back(shorts(284, {1}));
    if (im.x != 0 || im.y != 0) {
        // Positions are in resolution units (inches at 72 per inch).
        entries.push_back(rational(286, uint32_t(std::max(im.x, 0)), 72));
        entries.push_back(rational(287, uint32_t(std::max(im.y, 0)), 72));
    }
    entries.push_back(shorts(296, {2}));
    entries.push_back(ascii(305, im.software));
    if (predict) entries.push_back(shorts(317, {2}));
    if (im.channels > colours) {
        std::vector<uint16_t> extra;
        for (int c = colours; c < im.channels; ++c) extra.push_back(c == im.alphaChannel ? 1 : 0);
        entries.push_back(shorts(338, extra));
    }
    entries.push_back(shorts(339, std::vector<uint16_t>(size_t(im.channels), im.type == TiffImage::Type::Float ? 3 : 1)));
    if (im.fullWidth > 0 && im.fullHeight > 0 && (im.fullWidth != im.width || im.fullHeight != im.height)) {
        entries.push_back(longs(33300, {uint32_t(im.fullWidth)}));
        entries.push_back(longs(33301, {uint32_t(im.fullHeight)}));
    }
    if (im.worldToScreen) entries.push_back(floats(33305, im.worldToScreen, 16));
    if (im.worldToCamera) entries.push_back(floats(33306, im.worldToCamera, 16));

    // Values longer than 4 bytes go before the directory, each at an even offset.
    std::vector<uint8_t> tail;
    std::vector<uint32_t> valueAt(entries.size(), 0);
    for (size_t i = 0; i < entries.size(); ++i) {
        if (entries[i].bytes.size() <= 4) continue;
        if ((at + tail.size()) % 2) tail.push_back(0);
        valueAt[i] = uint32_t(at + tail.size());
        tail.insert(tail.end(), entries[i].bytes.begin(), entries[i].bytes.end());
    }
    if ((at + tail.size()) % 2) tail.push_back(0);
    uint64_t ifdAt = at + tail.size();
    if (ifdAt + 6 + 12 * entries.size() > UINT32_MAX) {
        error = "the image is too large for a TIFF file (4 GB)";
        return false;
    }
    put16(tail, uint16_t(entries.size()));
    for (size_t i = 0; i < entries.size(); ++i) {
        const Entry& e = entries[i];
        put16(tail, e.tag), put16(tail, e.type), put32(tail, e.count);
        if (e.bytes.size() <= 4) {
            std::vector<uint8_t> v = e.bytes;
            v.resize(4, 0);
            tail.insert(tail.end(), v.begin(), v.end());
        } else {
            put32(tail, valueAt[i]);
        }
    }
    put32(tail, 0);   // no further directory
    write(tail.data(), tail.size());
    uint8_t ifd[4];
    for (int i = 0; i < 4; ++i) ifd[i] = uint8_t(uint32_t(ifdAt) >> (8 * i));
    good = good && std::fseek(f.get(), 4, SEEK_SET) == 0;
    write(ifd, 4);
    good = good && std::fflush(f.get()) == 0;
    if (!good) {
        error = std::string("writing failed: ") + std::strerror(errno);
        return false;
    }
    FILE* raw_f = f.release();
    if (std::fclose(raw_f) != 0) {
        error = std::string("closing the file failed: ") + std::strerror(errno);
        return false;
    }
    return true;
}

}  // namespace ribbon
