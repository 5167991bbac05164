#include "libri/render/filters.h"

#include <cmath>

namespace ribbon {

namespace {

constexpr float kPiF = 3.14159265358979f;

float boxFilter(float x, float y, float xw, float yw) {
    return (std::fabs(x) <= 0.5f * xw && std::fabs(y) <= 0.5f * yw) ? 1.0f : 0.0f;
}
float triangleFilter(float x, float y, float xw, float yw) {
    float hx = 0.5f * xw, hy = 0.5f * yw;
    return std::fmax(0.0f, 1.0f - std::fabs(x) / hx) * std::fmax(0.0f, 1.0f - std::fabs(y) / hy);
}
float gaussianFilter(float x, float y, float xw, float yw) {
    x *= 2.0f / xw;
    y *= 2.0f / yw;
    return std::exp(-2.0f * (x * x + y * y));
}
float crKernel(float r) {
    r = std::fabs(r);
    if (r >= 2) return 0;
    if (r < 1) return 1.5f * r * r * r - 2.5f * r * r + 1;
    return -0.5f * r * r * r + 2.5f * r * r - 4 * r + 2;
}
float catmullRomFilter(float x, float y, float, float) { return crKernel(std::sqrt(x * x + y * y)); }
float separableCatmullRomFilter(float x, float y, float xw, float yw) {
    return crKernel(x * 4.0f / xw) * crKernel(y * 4.0f / yw);
}
float sinc1(float x) {
    x *= kPiF;
    return std::fabs(x) < 1e-6f ? 1.0f : std::sin(x) / x;
}
float sincFilter(float x, float y, float, float) { return sinc1(x) * sinc1(y); }
float mitchell1(float x) {
    // Mitchell-Netravali with B = C = 1/3, support |x| < 2.
    const float B = 1.0f / 3.0f, C = 1.0f / 3.0f;
    x = std::fabs(x);
    if (x < 1)
        return ((12 - 9 * B - 6 * C) * x * x * x + (-18 + 12 * B + 6 * C) * x * x + (6 - 2 * B)) / 6;
    if (x < 2)
        return ((-B - 6 * C) * x * x * x + (6 * B + 30 * C) * x * x + (-12 * B - 48 * C) * x + (8 * B + 24 * C)) / 6;
    return 0;
}
float mitchellFilter(float x, float y, float xw, float yw) { return mitchell1(x * 4.0f / xw) * mitchell1(y * 4.0f / yw); }
float blackmanHarris1(float x, float w) {
    // The four-term window over [-w/2, w/2].
    float t = (x / w + 0.5f);
    if (t < 0 || t > 1) return 0;
    const float a0 = 0.35875f, a1 = 0.48829f, a2 = 0.14128f, a3 = 0.01168f;
    return a0 - a1 * std::cos(2 * kPiF * t) + a2 * std::cos(4 * kPiF * t) - a3 * std::cos(6 * kPiF * t);
}
float blackmanHarrisFilter(float x, float y, float xw, float yw) {
    return blackmanHarris1(x, xw) * blackmanHarris1(y, yw);
}
float diskFilter(float x, float y, float xw, float yw) {
    float a = 2 * x / xw, b = 2 * y / yw;
    return a * a + b * b <= 1 ? 1.0f : 0.0f;
}
float besselFilter(float x, float y, float xw, float yw) {
    float a = 2 * x / xw, b = 2 * y / yw;
    float r = std::sqrt(a * a + b * b);
    if (r > 1) return 0;
    float t = std::sqrt(x * x + y * y) * kPiF;
    float j = t < 1e-6f ? 0.5f : float(std::cyl_bessel_j(1.0, double(t))) / t;
    return 2 * j * std::cos(r * 0.5f * kPiF);   // windowed by a cosine over the support
}
float lanczos1(float x, float w) {
    float a = 0.5f * w;
    if (std::fabs(x) >= a) return 0;
    return sinc1(x) * sinc1(x / a);
}
float lanczosFilter(float x, float y, float xw, float yw) { return lanczos1(x, xw) * lanczos1(y, yw); }

struct Named {
    const char* name;
    PixelFilterFn fn;
};
const Named kFilters[] = {{"box", boxFilter},
                          {"triangle", triangleFilter},
                          {"catmull-rom", catmullRomFilter},
                          {"separable-catmull-rom", separableCatmullRomFilter},
                          {"sinc", sincFilter},
                          {"gaussian", gaussianFilter},
                          {"mitchell", mitchellFilter},
                          {"blackman-harris", blackmanHarrisFilter},
                          {"disk", diskFilter},
                          {"bessel", besselFilter},
                          {"lanczos", lanczosFilter}};

}  // namespace

PixelFilterFn findPixelFilter(const std::string& name) {
    for (const auto& f : kFilters)
        if (name == f.name) return f.fn;
    return nullptr;
}

std::vector<std::string> pixelFilterNames() {
    std::vector<std::string> r;
    for (const auto& f : kFilters) r.push_back(f.name);
    return r;
}

FilterTable::FilterTable(PixelFilterFn fn, float xw, float yw)
    : rx_(0.5f * std::fmax(xw, 1e-3f)), ry_(0.5f * std::fmax(yw, 1e-3f)) {
    // 16 entries per pixel of support, at least 8 in all.
    nx_ = std::max(8, int(std::ceil(rx_ * 32)));
    ny_ = std::max(8, int(std::ceil(ry_ * 32)));
    sx_ = float(nx_) / (2 * rx_);
    sy_ = float(ny_) / (2 * ry_);
    table_.resize(size_t(nx_) * size_t(ny_));
    for (int j = 0; j < ny_; ++j)
        for (int i = 0; i < nx_; ++i) {
            float x = -rx_ + (float(i) + 0.5f) / sx_, y = -ry_ + (float(j) + 0.5f) / sy_;
            table_[size_t(j) * size_t(nx_) + size_t(i)] = fn(x, y, 2 * rx_, 2 * ry_);
        }
    // Separable when every entry is the product of its row's and column's entries through
    // the centre cell, divided by the centre value (to a relative 1e-5 of the largest).
    const int ic = nx_ / 2, jc = ny_ / 2;
    const float centre = table_[size_t(jc) * size_t(nx_) + size_t(ic)];
    float largest = 0;
    for (float v : table_) largest = std::max(largest, std::fabs(v));
    if (centre == 0 || largest == 0) return;
    std::vector<float> along(static_cast<size_t>(nx_ + 2)), across(static_cast<size_t>(ny_ + 2));
    for (int i = 0; i < nx_; ++i) along[size_t(i + 1)] = table_[size_t(jc) * size_t(nx_) + size_t(i)];
    for (int j = 0; j < ny_; ++j) across[size_t(j + 1)] = table_[size_t(j) * size_t(nx_) + size_t(ic)] / centre;
    for (int j = 0; j < ny_; ++j)
        for (int i = 0; i < nx_; ++i)
            if (std::fabs(along[size_t(i + 1)] * across[size_t(j + 1)] - table_[size_t(j) * size_t(nx_) + size_t(i)]) >
                1e-5f * largest)
                return;
    alongX_ = std::move(along);
    alongY_ = std::move(across);
}

}  // namespace ribbon
