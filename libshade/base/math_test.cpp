#include "libshade/base/math.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace ribbon;

static void expectNear(const Vec3& a, const Vec3& b, float eps = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

TEST(Math, TranslateIsInRowThree) {
    Matrix4 t = Matrix4::translate({1, 2, 3});
    EXPECT_EQ(t.data()[12], 1.0f);
    EXPECT_EQ(t.data()[13], 2.0f);
    EXPECT_EQ(t.data()[14], 3.0f);
    expectNear(t.transformPoint({1, 1, 1}), {2, 3, 4});
    expectNear(t.transformVector({1, 1, 1}), {1, 1, 1});
}

TEST(Math, RotateZTakesXToY) {
    expectNear(Matrix4::rotate(90, {0, 0, 1}).transformPoint({1, 0, 0}), {0, 1, 0});
    expectNear(Matrix4::rotate(90, {1, 0, 0}).transformPoint({0, 1, 0}), {0, 0, 1});
    expectNear(Matrix4::rotate(90, {0, 1, 0}).transformPoint({0, 0, 1}), {1, 0, 0});
}

TEST(Math, NewTransformAppliesFirst) {
    // RiSpec: Translate then Rotate in RIB order means the point is rotated first.
    Matrix4 ctm = Matrix4::translate({5, 0, 0});
    ctm = Matrix4::rotate(90, {0, 0, 1}) * ctm;
    expectNear(ctm.transformPoint({1, 0, 0}), {5, 1, 0});
}

TEST(Math, InverseOfProduct) {
    Matrix4 m = Matrix4::rotate(33, {1, 2, 3}) * Matrix4::scale({2, 3, 4}) *
                Matrix4::translate({1, -2, 7});
    Matrix4 inv;
    ASSERT_TRUE(m.inverse(inv));
    Matrix4 id = m * inv;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) EXPECT_NEAR(id(i, j), i == j ? 1.0f : 0.0f, 1e-5f);
    EXPECT_NEAR(m.determinant(), 24.0f, 1e-3f);
}

TEST(Math, SingularMatrixHasNoInverse) {
    Matrix4 z = Matrix4::scaled(0);
    Matrix4 out = Matrix4::translate({1, 1, 1});
    EXPECT_FALSE(z.inverse(out));
    EXPECT_EQ(out, Matrix4::translate({1, 1, 1}));
}

TEST(Math, NormalsStayPerpendicularUnderNonUniformScale) {
    Matrix4 m = Matrix4::scale({4, 1, 1});
    Vec3 tangent(1, -1, 0), normal(1, 1, 0);
    Vec3 t2 = m.transformVector(tangent);
    Vec3 n2 = Matrix4::transformNormal(m.inverseOrIdentity(), normal);
    EXPECT_NEAR(dot(t2, n2), 0.0f, 1e-6f);
}

TEST(Math, SkewTurnsFirstAxisByTheAngle) {
    Vec3 d1(0, 1, 0), d2(1, 0, 0);
    Matrix4 k = Matrix4::skew(30, d1, d2);
    Vec3 img = k.transformVector(d1);
    float angle = degrees(std::acos(dot(normalize(img), normalize(d1))));
    EXPECT_NEAR(angle, 30.0f, 1e-3f);
    // Points move only along d2.
    Vec3 p(0.3f, 2.0f, 5.0f);
    Vec3 q = k.transformPoint(p);
    EXPECT_NEAR(q.y, p.y, 1e-6f);
    EXPECT_NEAR(q.z, p.z, 1e-6f);
    EXPECT_NE(q.x, p.x);
}

TEST(Math, NormalizeZeroStaysZero) {
    EXPECT_EQ(normalize(Vec3()), Vec3());
    expectNear(normalize(Vec3(3, 0, 4)), {0.6f, 0, 0.8f});
}

TEST(Math, RoundClampedIsRoundThenClampWithNanAtTheLowEnd) {
    // Every quarter step over the range, the halves, and values beside them.
    for (int i = -4000; i <= 4000; ++i) {
        const float x = float(i) * 0.25f;
        for (float v : {x, std::nextafter(x, -1e9f), std::nextafter(x, 1e9f)}) {
            const float expected = std::min(std::max(std::round(v), -300.0f), 300.0f);
            EXPECT_EQ(ribbon::roundClamped(v, -300.0f, 300.0f), expected) << v;
        }
    }
    EXPECT_EQ(ribbon::roundClamped(0.49999997f, 0.0f, 255.0f), 0.0f);
    EXPECT_EQ(ribbon::roundClamped(254.5f, 0.0f, 255.0f), 255.0f);
    EXPECT_EQ(ribbon::roundClamped(1e30f, 0.0f, 255.0f), 255.0f);
    EXPECT_EQ(ribbon::roundClamped(-1e30f, 0.0f, 255.0f), 0.0f);
    EXPECT_EQ(ribbon::roundClamped(std::nanf(""), 0.0f, 255.0f), 0.0f);
}

TEST(Math, Hash64IsTheSplitmixFinaliser) {
    // Reference values of the splitmix64 generator seeded with 0 (its first outputs are
    // the finaliser of 1, 2, ... times the golden gamma, which hash64 adds itself).
    EXPECT_EQ(ribbon::hash64(0), 0xe220a8397b1dcdafull);
    EXPECT_EQ(ribbon::hash64(0x9e3779b97f4a7c15ull), 0x6e789e6aa1b965f4ull);
    const float u = ribbon::hashToUnit(ribbon::hash64(12345));
    EXPECT_GE(u, 0.0f);
    EXPECT_LT(u, 1.0f);
}
