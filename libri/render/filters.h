// Pixel filters: the RiSpec 3.2 set (box, triangle, catmull-rom, sinc, gaussian) and the
// PRMan ones (separable-catmull-rom, mitchell, blackman-harris, disk, bessel, lanczos).
// f(x, y, xwidth, ywidth) with x, y the offset from the pixel centre in pixels.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

namespace ribbon {

using PixelFilterFn = float (*)(float x, float y, float xwidth, float ywidth);

// The filter function for a name, or null for an unknown name.
PixelFilterFn findPixelFilter(const std::string& name);
std::vector<std::string> pixelFilterNames();

// A filter tabulated over its support for fast weights: weight(dx, dy) for offsets in
// pixels, zero outside [-xwidth/2, xwidth/2] x [-ywidth/2, ywidth/2].
class FilterTable {
public:
    FilterTable(PixelFilterFn fn, float xwidth, float ywidth);
    float radiusX() const { return rx_; }
    float radiusY() const { return ry_; }
    float weight(float dx, float dy) const {
        if (dx <= -rx_ || dx >= rx_ || dy <= -ry_ || dy >= ry_) return 0;
        int i = std::min(int((dx + rx_) * sx_), nx_ - 1), j = std::min(int((dy + ry_) * sy_), ny_ - 1);
        return table_[size_t(j) * size_t(nx_) + size_t(i)];
    }

    // A filter whose table is a product of a function of x and one of y (box, triangle,
    // gaussian, sinc, the separable Catmull-Rom, ...): weight(dx, dy) is then, to
    // rounding, weightX(dx) * weightY(dy) times a constant that the division by the sum
    // of the weights removes.
    // The factors are padded with a zero at both ends, so they are read without a branch
    // (offsets of finite samples only).
    bool separable() const { return !alongX_.empty(); }
    float weightX(float dx) const { return alongX_[padded(dx, rx_, sx_, nx_)]; }
    float weightY(float dy) const { return alongY_[padded(dy, ry_, sy_, ny_)]; }

private:
    // The padded index of offset d along an axis of radius r, s entries a pixel, n in all:
    // the entry weight() reads plus one, or 0 (a zero) outside the support.
    static size_t padded(float d, float r, float s, int n) {
        const int i = std::min(int(std::max((d + r) * s, 0.0f)), n - 1) + 1;
        return size_t((d > -r && d < r) ? i : 0);
    }
    float rx_, ry_;
    int nx_, ny_;
    float sx_, sy_;
    std::vector<float> table_;
    std::vector<float> alongX_, alongY_;   // the factors of a separable table (padded), else empty
};

}  // namespace ribbon
