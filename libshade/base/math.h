// Small vector and matrix types shared by every layer.
//
// RenderMan conventions hold throughout: points are row vectors, a matrix transforms a
// point by p' = p * M, translations sit in row 3 (elements 12..14), and a new transform
// is applied before the current one (current = new * current). Angles given to the
// builders are in degrees, as in the Ri requests.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace ribbon {

constexpr float kPi = 3.14159265358979323846f;

inline float radians(float degrees) { return degrees * (kPi / 180.0f); }
inline float degrees(float radians) { return radians * (180.0f / kPi); }
inline float clampf(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }
// floor(v) as an int, clamped to +-1e9 (NaN gives -1e9), without a call into libm.
inline int floorToInt(float v) {
    v = v > -1e9f ? v : -1e9f;
    v = v < 1e9f ? v : 1e9f;
    const int i = int(v);
    return i - int(float(i) > v);
}

// The splitmix64 finaliser: a well-mixed 64-bit hash of x.
inline uint64_t hash64(uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}
// A hash as a float in [0, 1) (its top 24 bits).
inline float hashToUnit(uint64_t h) { return float(h >> 40) * (1.0f / 16777216.0f); }

// x rounded to the nearest integer (halves away from zero) and clamped to the integers
// [lo, hi] (|lo|, |hi| < 2^23); NaN gives lo. Without branches or a call into libm (the
// baseline x86-64 has no rounding instruction), for quantising pixels.
inline float roundClamped(float x, float lo, float hi) {
    x = x > lo ? x : lo;   // NaN too
    x = x < hi ? x : hi;
    const float t = float(int64_t(x));   // toward zero
    const float f = x - t;                // exact
    return t + (f >= 0.5f ? 1.0f : 0.0f) - (f <= -0.5f ? 1.0f : 0.0f);
}
inline float lerpf(float a, float b, float t) { return a + (b - a) * t; }

struct Vec3 {
    float x = 0, y = 0, z = 0;

    constexpr Vec3() = default;
    constexpr Vec3(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}
    constexpr explicit Vec3(float s) : x(s), y(s), z(s) {}

    float& operator[](int i) { return (&x)[i]; }
    float operator[](int i) const { return (&x)[i]; }

    Vec3 operator-() const { return {-x, -y, -z}; }
    Vec3& operator+=(const Vec3& b) { x += b.x; y += b.y; z += b.z; return *this; }
    Vec3& operator-=(const Vec3& b) { x -= b.x; y -= b.y; z -= b.z; return *this; }
    Vec3& operator*=(float s) { x *= s; y *= s; z *= s; return *this; }
};

inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(const Vec3& a, const Vec3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline Vec3 operator*(const Vec3& a, float s) { return {a.x * s, a.y * s, a.z * s}; }
inline Vec3 operator*(float s, const Vec3& a) { return {a.x * s, a.y * s, a.z * s}; }
inline Vec3 operator/(const Vec3& a, float s) { return a * (1.0f / s); }
inline bool operator==(const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }
inline bool operator!=(const Vec3& a, const Vec3& b) { return !(a == b); }

inline float dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length(const Vec3& a) { return std::sqrt(dot(a, a)); }
// A zero vector stays zero (RSL normalize semantics).
inline Vec3 normalize(const Vec3& a) {
    float l = length(a);
    return l > 0 ? a * (1.0f / l) : Vec3();
}
inline Vec3 vmin(const Vec3& a, const Vec3& b) {
    return {std::fmin(a.x, b.x), std::fmin(a.y, b.y), std::fmin(a.z, b.z)};
}
inline Vec3 vmax(const Vec3& a, const Vec3& b) {
    return {std::fmax(a.x, b.x), std::fmax(a.y, b.y), std::fmax(a.z, b.z)};
}

// A 4x4 matrix, row-major, for row vectors (p' = p * M).
struct Matrix4 {
    float m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};

    Matrix4() = default;
    // From 16 floats in RIB order (row by row).
    explicit Matrix4(const float* v16);
    static Matrix4 scaled(float s);   // s * identity; scaled(0) is the zero matrix

    float* data() { return &m[0][0]; }
    const float* data() const { return &m[0][0]; }
    float operator()(int r, int c) const { return m[r][c]; }
    float& operator()(int r, int c) { return m[r][c]; }

    bool isIdentity() const;
    Matrix4 transposed() const;
    float determinant() const;
    // The inverse; a singular matrix gives false and leaves `out` untouched.
    bool inverse(Matrix4& out) const;
    Matrix4 inverseOrIdentity() const;

    // p' = (p, 1) * M with the homogeneous divide (a zero w leaves the division out).
    Vec3 transformPoint(const Vec3& p) const;
    // v' = (v, 0) * M: no translation.
    Vec3 transformVector(const Vec3& v) const;
    // Normals transform by the inverse transpose; pass the inverse of the point matrix.
    static Vec3 transformNormal(const Matrix4& inverse, const Vec3& n);

    // Builders for the Ri transforms (angles in degrees).
    static Matrix4 translate(const Vec3& d);
    static Matrix4 scale(const Vec3& s);
    static Matrix4 rotate(float angleDegrees, const Vec3& axis);
    static Matrix4 skew(float angleDegrees, const Vec3& a, const Vec3& b);
};

Matrix4 operator*(const Matrix4& a, const Matrix4& b);
bool operator==(const Matrix4& a, const Matrix4& b);
inline bool operator!=(const Matrix4& a, const Matrix4& b) { return !(a == b); }

}  // namespace ribbon
