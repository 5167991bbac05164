// The VM on hand-written .slo programs: control flow under masks, derivatives, lights,
// message passing, spaces, the non-finite policy and the limits. Expected values are
// computed independently in each test.
#include "libshade/vm/vm_pvt.h"
#include "libshade/vm/vm_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace ribbon;
using ribbon::test::slo;
using ribbon::test::TestGrid;
using ribbon::test::TestServices;

namespace {

struct Fixture {
    TestServices services;
    DiagnosticList diags;
    ShadingSystem system{services, diags};

    std::shared_ptr<const LoadedShader> load(const std::string& text) {
        auto sh = system.loadText(text, "test.slo");
        EXPECT_TRUE(sh) << diags.text();
        return sh;
    }
    std::shared_ptr<ShaderInstance> instance(const std::string& text, const ParamList& params = {},
                                             const Matrix4& shaderToCurrent = Matrix4()) {
        auto sh = load(text);
        return sh ? system.instantiate(sh, params, shaderToCurrent) : nullptr;
    }
};

std::vector<float> outputOf(ShadingContext& ctx, const ShaderInstance& inst, const std::string& name, int n,
                            int comps = 1) {
    bool varying = false;
    const float* f = ctx.output(inst, name, &varying);
    std::vector<float> r;
    if (!f) return r;
    for (int k = 0; k < comps; ++k)
        for (int i = 0; i < n; ++i) r.push_back(varying ? f[k * n + i] : f[k]);
    return r;
}

}  // namespace

TEST(Vm, ArithmeticBroadcastsUniforms) {
    Fixture fx;
    auto inst = fx.instance(slo("surface", "arith",
                                {"global varying color Ci", "global varying color Cs", "const uniform float $c0 = 0.5",
                                 "const uniform color $c1 = 0.1 0.2 0.3", "temp varying color $t0"},
                                {"mul $t0 Cs $c0", "add Ci $t0 $c1"}));
    ASSERT_TRUE(inst);
    TestGrid g(4, 3);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    for (int k = 0; k < g.n; ++k) {
        EXPECT_FLOAT_EQ(g.comp(g.Ci, k, 0), g.comp(g.Cs, k, 0) * 0.5f + 0.1f);
        EXPECT_FLOAT_EQ(g.comp(g.Ci, k, 1), g.comp(g.Cs, k, 1) * 0.5f + 0.2f);
        EXPECT_FLOAT_EQ(g.comp(g.Ci, k, 2), 0.5f * 0.5f + 0.3f);
    }
}

TEST(Vm, VaryingIfRunsBothBranchesUnderMasks) {
    Fixture fx;
    auto inst = fx.instance(slo("surface", "iftest",
                                {"global varying float s", "global varying color Ci", "const uniform float $c0 = 0.5",
                                 "const uniform float $c1 = 1", "const uniform float $c2 = 0", "temp varying float $t0"},
                                {"gt $t0 s $c0", "if $t0 -> 3 4", "assign Ci $c1", "assign Ci $c2"}));
    ASSERT_TRUE(inst);
    TestGrid g(5, 2);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    for (int k = 0; k < g.n; ++k) EXPECT_EQ(g.comp(g.Ci, k, 1), g.s[size_t(k)] > 0.5f ? 1.0f : 0.0f) << k;
}

TEST(Vm, LoopWithVaryingBreak) {
    // sum = 0; for (i = 0; i < 10; i += 1) { if (i > s * 10) break; sum += 1; }
    Fixture fx;
    auto inst = fx.instance(slo("surface", "loop",
                                {"global varying float s", "oparam varying float sum = 0", "local uniform float i",
                                 "const uniform float $c0 = 0", "const uniform float $c1 = 10",
                                 "const uniform float $c2 = 1", "temp uniform float $t0", "temp varying float $t1",
                                 "temp varying float $t2"},
                                {"assign i $c0", "loop $t0 -> 3 8 9", "lt $t0 i $c1", "mul $t1 s $c1", "gt $t2 i $t1",
                                 "if $t2 -> 7 7", "break", "add sum sum $c2", "add i i $c2"}));
    ASSERT_TRUE(inst);
    TestGrid g(4, 1);   // s = 0, 1/3, 2/3, 1
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst)) << fx.diags.text();
    auto sum = outputOf(ctx, *inst, "sum", g.n);
    ASSERT_EQ(sum.size(), 4u);
    EXPECT_EQ(sum[0], 1.0f);    // i = 0 only
    EXPECT_EQ(sum[1], 4.0f);    // i <= 3.33
    EXPECT_EQ(sum[2], 7.0f);    // i <= 6.67
    EXPECT_EQ(sum[3], 10.0f);   // never breaks
}

TEST(Vm, ContinueSkipsTheRestOfTheBody) {
    // for (i = 0; i < 6; i += 1) { if (i < s * 6) continue; sum += 1; }  -> 6 - ceil(6 s)
    Fixture fx;
    auto inst = fx.instance(slo("surface", "cont",
                                {"global varying float s", "oparam varying float sum = 0", "local uniform float i",
                                 "const uniform float $c0 = 0", "const uniform float $c1 = 6",
                                 "const uniform float $c2 = 1", "temp uniform float $t0", "temp varying float $t1",
                                 "temp varying float $t2"},
                                {"assign i $c0", "loop $t0 -> 3 8 9", "lt $t0 i $c1", "mul $t1 s $c1", "lt $t2 i $t1",
                                 "if $t2 -> 7 7", "continue", "add sum sum $c2", "add i i $c2"}));
    ASSERT_TRUE(inst);
    TestGrid g(5, 1);   // 6 s = 0, 1.5, 3, 4.5, 6: exact in floating point
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    auto sum = outputOf(ctx, *inst, "sum", g.n);
    for (int k = 0; k < 5; ++k) {
        float want = 0;
        for (int i = 0; i < 6; ++i) want += float(i) >= 6.0f * g.s[size_t(k)] ? 1.0f : 0.0f;
        EXPECT_EQ(sum[size_t(k)], want) << k;
    }
}

TEST(Vm, ReturnLeavesTheFunctionBlockOnly) {
    // An inlined function: block { if (s > 0.5) { r = 1; return; } r = 2; } then x = r + 10.
    Fixture fx;
    auto inst = fx.instance(slo("surface", "ret",
                                {"global varying float s", "oparam varying float x = 0", "local varying float r",
                                 "const uniform float $c0 = 0.5", "const uniform float $c1 = 1",
                                 "const uniform float $c2 = 2", "const uniform float $c10 = 10", "temp varying float $t0"},
                                {"block -> 6", "gt $t0 s $c0", "if $t0 -> 5 5", "assign r $c1", "return", "assign r $c2",
                                 "add x r $c10"}));
    ASSERT_TRUE(inst);
    TestGrid g(4, 1);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    auto x = outputOf(ctx, *inst, "x", g.n);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(x[size_t(k)], g.s[size_t(k)] > 0.5f ? 11.0f : 12.0f) << k;
}

TEST(Vm, DerivativeOfSquareIsTwoU) {
    Fixture fx;
    auto inst = fx.instance(slo("surface", "deriv",
                                {"global varying float u", "oparam varying float d = 0", "temp varying float $t0"},
                                {"mul $t0 u u", "Du d $t0"}));
    ASSERT_TRUE(inst);
    TestGrid g(9, 3);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    auto d = outputOf(ctx, *inst, "d", g.n);
    float h = 1.0f / 8.0f;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 9; ++i) {
            float uu = float(i) * h, got = d[size_t(j * 9 + i)];
            if (i == 0) EXPECT_NEAR(got, h, 1e-5f);                  // one-sided at the edges
            else if (i == 8) EXPECT_NEAR(got, 2.0f - h, 1e-5f);
            else EXPECT_NEAR(got, 2.0f * uu, 1e-5f);                 // centred differences are exact
        }
}

TEST(Vm, CalculatenormalOfAPlane) {
    Fixture fx;
    auto inst = fx.instance(slo("surface", "cn", {"global varying point P", "oparam varying normal nn = 0 0 0"},
                                {"calculatenormal nn P"}));
    ASSERT_TRUE(inst);
    TestGrid g(4, 4);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    auto nn = outputOf(ctx, *inst, "nn", g.n, 3);
    for (int k = 0; k < g.n; ++k) {
        EXPECT_NEAR(nn[size_t(k)], 0.0f, 1e-6f);
        EXPECT_NEAR(nn[size_t(2 * g.n + k)], 1.0f, 1e-5f);
    }
}

namespace {

// distantlight-like: solar(to - from, 0) { Cl = intensity * lightcolor; }
const std::vector<std::string> kDistantSyms = {
    "param uniform float intensity = 1",   "param uniform color lightcolor = 1 1 1",
    "param uniform point from space \"shader\" = 0 0 0", "param uniform point to space \"shader\" = 0 0 1",
    "param uniform string __category = \"\"", "global varying vector L", "global varying color Cl",
    "const uniform float $c0 = 0",         "temp uniform vector $t0"};
const std::vector<std::string> kDistantCode = {"sub $t0 to from", "solar $t0 $c0 -> 3", "mul Cl lightcolor intensity"};

ParamList lightParams(float intensity, Vec3 to, const std::string& category = "") {
    ParamList p;
    Param a;
    a.name = Symbol("intensity");
    a.decl.type = ParamType::Float;
    a.decl.declared = true;
    a.floats = {intensity};
    p.add(a);
    Param b;
    b.name = Symbol("to");
    b.decl.type = ParamType::Point;
    b.decl.declared = true;
    b.floats = {to.x, to.y, to.z};
    p.add(b);
    if (!category.empty()) {
        Param c;
        c.name = Symbol("__category");
        c.decl.type = ParamType::String;
        c.decl.declared = true;
        c.strings = {category};
        p.add(c);
    }
    return p;
}

}  // namespace

TEST(Vm, DiffuseUnderADistantLight) {
    Fixture fx;
    auto light = fx.instance(slo("light", "distant", kDistantSyms, kDistantCode), lightParams(2.0f, {0, -1, -1}));
    auto surf = fx.instance(slo("surface", "diff", {"global varying normal N", "global varying color Ci"},
                                {"diffuse Ci N"}));
    ASSERT_TRUE(light && surf);
    EXPECT_FALSE(light->shader().isAmbientLight());
    TestGrid g(3, 3);
    g.points.lights.push_back({light.get()});
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*surf)) << fx.diags.text();
    // The light travels along (0,-1,-1)/sqrt(2); N = +z, so N.L = 1/sqrt(2).
    for (int k = 0; k < g.n; ++k) EXPECT_NEAR(g.comp(g.Ci, k, 0), 2.0f / std::sqrt(2.0f), 1e-5f);
    EXPECT_EQ(ctx.stats().lightRuns, 1u);
}

TEST(Vm, LightBehindTheSurfaceGivesNothing) {
    Fixture fx;
    auto light = fx.instance(slo("light", "distant", kDistantSyms, kDistantCode), lightParams(1.0f, {0, 0, 1}));
    auto surf = fx.instance(slo("surface", "diff", {"global varying normal N", "global varying color Ci"},
                                {"diffuse Ci N"}));
    TestGrid g(2, 2);
    g.points.lights.push_back({light.get()});
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*surf));
    for (int k = 0; k < g.n; ++k) EXPECT_EQ(g.comp(g.Ci, k, 0), 0.0f);
}

TEST(Vm, AmbientLightsOnlyReachAmbient) {
    Fixture fx;
    auto amb = fx.instance(slo("light", "amb",
                               {"param uniform float intensity = 0.25", "global varying color Cl",
                                "const uniform color $c1 = 1 0.5 0"},
                               {"mul Cl $c1 intensity"}));
    auto surf = fx.instance(slo("surface", "amb", {"global varying normal N", "global varying color Ci",
                                                   "oparam varying color d = 0 0 0"},
                                {"ambient Ci", "diffuse d N"}));
    ASSERT_TRUE(amb && surf);
    EXPECT_TRUE(amb->shader().isAmbientLight());
    TestGrid g(2, 2);
    g.points.lights.push_back({amb.get()});
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*surf));
    EXPECT_FLOAT_EQ(g.comp(g.Ci, 0, 0), 0.25f);
    EXPECT_FLOAT_EQ(g.comp(g.Ci, 0, 1), 0.125f);
    EXPECT_EQ(outputOf(ctx, *surf, "d", g.n)[0], 0.0f);
}

TEST(Vm, IlluminanceCategories) {
    Fixture fx;
    auto key = fx.instance(slo("light", "distant", kDistantSyms, kDistantCode), lightParams(1, {0, 0, -1}, "key"));
    auto fill = fx.instance(slo("light", "distant", kDistantSyms, kDistantCode), lightParams(10, {0, 0, -1}, "fill,rim"));
    ASSERT_TRUE(key && fill);
    auto run = [&](const std::string& category) {
        auto surf = fx.instance(slo("surface", "cat",
                                    {"global varying point P", "global varying color Ci", "global varying color Cl",
                                     "const uniform string $c0 = \"" + category + "\""},
                                    {"illuminance $c0 P -> 2", "add Ci Ci Cl"}));
        TestGrid g(2, 1);
        g.points.lights = {{key.get()}, {fill.get()}};
        ShadingContext ctx(fx.system);
        ctx.beginBatch(g.points);
        EXPECT_TRUE(ctx.run(*surf));
        return g.comp(g.Ci, 1, 0);
    };
    EXPECT_FLOAT_EQ(run(""), 11.0f);
    EXPECT_FLOAT_EQ(run("key"), 1.0f);
    EXPECT_FLOAT_EQ(run("rim"), 10.0f);
    EXPECT_FLOAT_EQ(run("-key"), 10.0f);
    EXPECT_FLOAT_EQ(run("key|fill"), 11.0f);
    EXPECT_FLOAT_EQ(run("key&fill"), 0.0f);
}

TEST(Vm, IlluminanceConeSelectsLights) {
    Fixture fx;
    auto light = fx.instance(slo("light", "distant", kDistantSyms, kDistantCode), lightParams(1, {0, -1, -1}));
    // illuminance(P, N, angle): the light is 45 degrees off N.
    auto surf = [&](float angle) {
        return fx.instance(slo("surface", "cone",
                               {"global varying point P", "global varying normal N", "global varying color Ci",
                                "global varying color Cl", "const uniform float $a = " + std::to_string(angle)},
                               {"illuminance P N $a -> 2", "add Ci Ci Cl"}));
    };
    for (float angle : {0.7f, 0.9f}) {
        auto s = surf(angle);
        TestGrid g(2, 1);
        g.points.lights = {{light.get()}};
        ShadingContext ctx(fx.system);
        ctx.beginBatch(g.points);
        ASSERT_TRUE(ctx.run(*s));
        EXPECT_EQ(g.comp(g.Ci, 0, 0), angle > kPi / 4 ? 1.0f : 0.0f) << angle;
    }
}

TEST(Vm, LightsourceReadsTheCurrentLight) {
    Fixture fx;
    auto light = fx.instance(slo("light", "distant", kDistantSyms, kDistantCode), lightParams(3, {0, 0, -1}));
    auto surf = fx.instance(slo("surface", "ls",
                                {"global varying point P", "global varying color Ci", "local varying float x",
                                 "local varying float ok", "const uniform string $c0 = \"intensity\""},
                                {"illuminance P -> 3", "lightsource ok $c0 x", "add Ci Ci x"}));
    TestGrid g(2, 1);
    g.points.lights = {{light.get()}};
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*surf));
    EXPECT_FLOAT_EQ(g.comp(g.Ci, 0, 0), 3.0f);
}

TEST(Vm, DisplacementOutputsReachTheSurface) {
    Fixture fx;
    auto disp = fx.instance(slo("displacement", "d", {"global varying float u", "oparam varying float bumpiness = 0"},
                                {"assign bumpiness u"}));
    auto surf = fx.instance(slo("surface", "s",
                                {"global varying color Ci", "local varying float x", "local varying float ok",
                                 "const uniform string $c0 = \"bumpiness\""},
                                {"displacement ok $c0 x", "assign Ci x"}));
    TestGrid g(3, 1);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*disp));
    ASSERT_TRUE(ctx.run(*surf));
    for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(g.comp(g.Ci, k, 0), g.u[size_t(k)]);
}

TEST(Vm, ParametersFromTheRequestAndSpaces) {
    Fixture fx;
    ParamList params;
    Param kd;
    kd.name = Symbol("Kd");
    kd.floats = {0.25f};   // undeclared: the shader's type applies
    params.add(kd);
    Param from;
    from.name = Symbol("from");
    from.decl.type = ParamType::Point;
    from.decl.declared = true;
    from.floats = {1, 0, 0};
    params.add(from);
    Matrix4 shaderToCurrent = Matrix4::translate({0, 0, 5});
    auto inst = fx.instance(slo("surface", "p",
                                {"param uniform float Kd = 0.5", "param uniform point from = 0 0 0",
                                 "param uniform point at space \"shader\" = 0 0 1", "global varying color Ci",
                                 "global varying color Cs", "oparam varying point f = 0 0 0",
                                 "oparam varying point a = 0 0 0"},
                                {"mul Ci Cs Kd", "assign f from", "assign a at"}),
                            params, shaderToCurrent);
    ASSERT_TRUE(inst);
    TestGrid g(2, 1);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    EXPECT_FLOAT_EQ(g.comp(g.Ci, 1, 0), 0.25f);
    auto f = outputOf(ctx, *inst, "f", g.n, 3);
    EXPECT_FLOAT_EQ(f[0], 1.0f);
    EXPECT_FLOAT_EQ(f[size_t(2 * g.n)], 5.0f);   // from the request: shader space -> current
    auto a = outputOf(ctx, *inst, "a", g.n, 3);
    EXPECT_FLOAT_EQ(a[size_t(2 * g.n)], 6.0f);   // default in "shader" space
}

TEST(Vm, PrimitiveVariablesOverrideParameters) {
    Fixture fx;
    auto inst = fx.instance(slo("surface", "pv", {"param varying float Kd = 0.5", "global varying color Ci"},
                                {"assign Ci Kd"}));
    TestGrid g(3, 1);
    std::vector<float> kd = {0.1f, 0.2f, 0.3f};
    g.points.primvars.push_back({Symbol("Kd"), {TypeCode::Float, 0}, true, kd.data(), nullptr});
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(g.comp(g.Ci, k, 0), kd[size_t(k)]);
}

TEST(Vm, BadRequestParametersAreReported) {
    Fixture fx;
    ParamList params;
    Param p;
    p.name = Symbol("Kx");
    p.floats = {1};
    params.add(p);
    Param q;
    q.name = Symbol("Kd");
    q.decl.type = ParamType::String;
    q.decl.declared = true;
    q.strings = {"oops"};
    params.add(q);
    auto inst = fx.instance(slo("surface", "bad", {"param uniform float Kd = 0.5", "global varying color Ci"},
                                {"assign Ci Kd"}),
                            params);
    ASSERT_TRUE(inst);
    std::string text = fx.diags.text();
    EXPECT_NE(text.find("shader 'bad' has no parameter 'Kx'"), std::string::npos) << text;
    EXPECT_NE(text.find("parameter 'Kd' of shader 'bad' is declared uniform string"), std::string::npos) << text;
    EXPECT_FLOAT_EQ(inst->paramValue("Kd")->floats[0], 0.5f);
}

TEST(Vm, TransformToNamedSpace) {
    Fixture fx;
    fx.services.spaces["world"] = Matrix4::translate({1, 2, 3});   // world -> current
    auto inst = fx.instance(slo("surface", "xf",
                                {"global varying point P", "oparam varying point w = 0 0 0",
                                 "const uniform string $c0 = \"world\""},
                                {"transform w $c0 P"}));
    TestGrid g(2, 2);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    auto w = outputOf(ctx, *inst, "w", g.n, 3);
    for (int k = 0; k < g.n; ++k) {
        EXPECT_FLOAT_EQ(w[size_t(k)], g.comp(g.P, k, 0) - 1.0f);
        EXPECT_FLOAT_EQ(w[size_t(2 * g.n + k)], -3.0f);
    }
}

TEST(Vm, NoiseRangesAndCells) {
    Fixture fx;
    auto inst = fx.instance(slo("surface", "nz",
                                {"global varying point P", "oparam varying float nz = 0", "oparam varying float cz = 0",
                                 "oparam varying float lat = 0", "temp varying point $t0", "temp varying point $t1",
                                 "const uniform float $c0 = 7.3", "const uniform float $c1 = 8"},
                                {"mul $t0 P $c0", "noise nz $t0", "cellnoise cz $t0", "mul $t1 P $c1", "noise lat $t1"}));
    ASSERT_TRUE(inst);
    TestGrid g(65, 65);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    auto nz = outputOf(ctx, *inst, "nz", g.n), cz = outputOf(ctx, *inst, "cz", g.n),
         lat = outputOf(ctx, *inst, "lat", g.n);
    double mean = 0;
    float lo = 1, hi = 0;
    for (float x : nz) {
        mean += x;
        lo = std::fmin(lo, x);
        hi = std::fmax(hi, x);
    }
    mean /= double(nz.size());
    EXPECT_NEAR(mean, 0.5, 0.05);
    EXPECT_GE(lo, 0.0f);
    EXPECT_LE(hi, 1.0f);
    EXPECT_GT(hi - lo, 0.5f);   // it varies over most of its range
    // Every eighth grid point of P*8 is a lattice point, where gradient noise is 0.5.
    for (int j = 0; j < 65; j += 8)
        for (int i = 0; i < 65; i += 8) EXPECT_NEAR(lat[size_t(j * 65 + i)], 0.5f, 1e-6f);
    // cellnoise is constant inside a cell: P*7.3 stays in cell 0 for u < 1/7.3.
    EXPECT_EQ(cz[0], cz[1]);
    EXPECT_NE(cz[0], cz[64]);
    // The same input gives the same value (no hidden state).
    ShadingContext ctx2(fx.system);
    ctx2.beginBatch(g.points);
    ctx2.run(*inst);
    EXPECT_EQ(outputOf(ctx2, *inst, "nz", g.n), nz);
}

TEST(Vm, GridNoiseIsThePointByPointNoise) {
    // noise of a varying point runs batched; pnoise with zero periods takes the point by
    // point path with the same lattice, so the two must agree exactly, also below zero.
    Fixture fx;
    auto inst = fx.instance(slo("surface", "nb",
                                {"global varying point P", "oparam varying float a = 0", "oparam varying float b = 0",
                                 "oparam varying color c = 0 0 0", "oparam varying color d = 0 0 0",
                                 "temp varying point $t0", "const uniform float $c0 = 7.3",
                                 "const uniform float $c1 = 50.3", "const uniform point $c2 = 0 0 0"},
                                {"mul $t0 P $c0", "sub $t0 $t0 $c1", "noise a $t0", "pnoise b $t0 $c2", "noise c $t0",
                                 "pnoise d $t0 $c2"}));
    ASSERT_TRUE(inst) << fx.diags.text();
    TestGrid g(37, 29);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    EXPECT_EQ(outputOf(ctx, *inst, "a", g.n), outputOf(ctx, *inst, "b", g.n));
    EXPECT_EQ(outputOf(ctx, *inst, "c", g.n, 3), outputOf(ctx, *inst, "d", g.n, 3));
}

TEST(Vm, GridNoiseIsThePointByPointNoiseAtAnyPoint) {
    // The batched noise (vector code where the processor has it) against the point by
    // point one over points spread in all three coordinates, across the sign, near and on
    // lattice planes, at the edge of the lattice range, and NaN and infinities (taken as
    // 0); 1001 points, so the last block is short.
    Fixture fx;
    auto inst = fx.instance(slo("surface", "nb",
                                {"global varying point P", "oparam varying float a = 0", "oparam varying float b = 0",
                                 "oparam varying color c = 0 0 0", "oparam varying color d = 0 0 0",
                                 "const uniform point $c0 = 0 0 0"},
                                {"noise a P", "pnoise b P $c0", "noise c P", "pnoise d P $c0"}));
    ASSERT_TRUE(inst) << fx.diags.text();
    TestGrid g(77, 13);
    const float special[] = {0.0f, -0.0f, 1.0f, -1.0f, 255.0f, 256.0f, -257.0f, 0.99999994f, -0.99999994f,
                             1e-40f, -1e-40f, 1073741760.0f, -1073741760.0f, 1073741824.0f, -1073741824.0f,
                             1e30f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                             -std::numeric_limits<float>::infinity(), 16777216.0f, -8388607.5f};
    const int ns = int(sizeof special / sizeof special[0]);
    uint32_t state = 12345;
    auto next = [&] {
        state = state * 1664525u + 1013904223u;
        return float(state >> 8) / float(1 << 24);
    };
    for (int k = 0; k < g.n; ++k)
        for (int c = 0; c < 3; ++c) {
            float scale = k % 4 == 0 ? 1000.0f : (k % 4 == 1 ? 10.0f : 1.0f);
            float x = (next() - 0.5f) * 2.0f * scale;
            if (k < ns * 3) x = special[(k + c * 7) % ns];
            g.P[size_t(c * g.n + k)] = x;
        }
    // Both batched forms: the vector one (where this processor has it) and the portable one.
    for (bool vector : {true, false}) {
        vm::allowVectorNoise(vector);
        ShadingContext ctx(fx.system);
        ctx.beginBatch(g.points);
        ASSERT_TRUE(ctx.run(*inst));
        auto a = outputOf(ctx, *inst, "a", g.n), b = outputOf(ctx, *inst, "b", g.n);
        auto c = outputOf(ctx, *inst, "c", g.n, 3), d = outputOf(ctx, *inst, "d", g.n, 3);
        EXPECT_EQ(a, b) << "vector form allowed: " << vector;
        EXPECT_EQ(c, d) << "vector form allowed: " << vector;
        // Not a constant: the values spread over the range.
        float lo = *std::min_element(a.begin(), a.end()), hi = *std::max_element(a.begin(), a.end());
        EXPECT_LT(lo, 0.3f);
        EXPECT_GT(hi, 0.7f);
    }
    vm::allowVectorNoise(true);
}

TEST(Vm, SplineThroughLinearDataIsLinear) {
    Fixture fx;
    auto inst = fx.instance(slo("surface", "sp",
                                {"global varying float u", "oparam varying float y = 0", "const uniform float $c0 = 0",
                                 "const uniform float $c1 = 1", "const uniform float $c2 = 2",
                                 "const uniform float $c3 = 3", "const uniform float $c4 = 4"},
                                {"spline y u $c0 $c1 $c2 $c3 $c4"}));
    ASSERT_TRUE(inst) << fx.diags.text();
    TestGrid g(5, 1);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    auto y = outputOf(ctx, *inst, "y", g.n);
    // catmull-rom over 0..4 interpolates 1..3 as u goes 0..1.
    for (int k = 0; k < 5; ++k) EXPECT_NEAR(y[size_t(k)], 1.0f + 2.0f * g.u[size_t(k)], 1e-5f);
}

TEST(Vm, TextureGoesToTheRendererWithTheGridsCoordinates) {
    Fixture fx;
    auto inst = fx.instance(slo("surface", "tx",
                                {"global varying color Ci", "const uniform string $c0 = \"map.tex\"",
                                 "const uniform float $c1 = 0"},
                                {"texture Ci $c0 $c1"}));
    ASSERT_TRUE(inst) << fx.diags.text();
    TestGrid g(3, 2);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    EXPECT_EQ(fx.services.textureCalls, 1);   // one call for the whole grid
    for (int k = 0; k < g.n; ++k) {
        EXPECT_FLOAT_EQ(g.comp(g.Ci, k, 0), g.s[size_t(k)] + 10.0f * g.t[size_t(k)]);
        EXPECT_FLOAT_EQ(g.comp(g.Ci, k, 2), g.s[size_t(k)] + 10.0f * g.t[size_t(k)] + 2.0f);
    }
}

TEST(Vm, PrintfPrintsPerActivePoint) {
    Fixture fx;
    auto inst = fx.instance(slo("surface", "pf",
                                {"global varying float s", "const uniform string $c0 = \"s=%.2f\"",
                                 "const uniform float $h = 0.5", "temp varying float $t0"},
                                {"gt $t0 s $h", "if $t0 -> 3 3", "printf $c0 | s"}));
    ASSERT_TRUE(inst) << fx.diags.text();
    TestGrid g(5, 1);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    EXPECT_EQ(fx.services.messages, (std::vector<std::string>{"s=0.75", "s=1.00"}));
}

TEST(Vm, NonFiniteValuesAreZeroedCountedAndLocated) {
    Fixture fx;
    auto inst = fx.instance(slo("surface", "nan",
                                {"global varying color Ci", "const uniform float $big = 1e30", "temp varying float $t0"},
                                {"mul $t0 $big $big @0:3", "assign Ci $t0 @0:4"}));
    ASSERT_TRUE(inst);
    TestGrid g(2, 1);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ctx.run(*inst);
    EXPECT_EQ(g.comp(g.Ci, 0, 0), 0.0f);
    EXPECT_EQ(ctx.stats().nonFinite, 6u);
    EXPECT_NE(fx.diags.text().find("produced NaN or infinite values in Ci"), std::string::npos) << fx.diags.text();
    // The next batch checks every instruction and names the line that made the value.
    ctx.beginBatch(g.points);
    ctx.run(*inst);
    EXPECT_NE(fx.diags.text().find("nan.sl:3: warning: shader 'nan': mul() produced a NaN or infinite value"),
              std::string::npos)
        << fx.diags.text();
}

TEST(Vm, RunawayLoopIsStopped) {
    Fixture fx;
    fx.system.setLoopLimit(1000);
    auto inst = fx.instance(slo("surface", "spin",
                                {"global varying color Ci", "const uniform float $one = 1", "local varying float x"},
                                {"loop $one -> 1 2 2 @0:2", "add x x $one @0:3"}));
    ASSERT_TRUE(inst);
    TestGrid g(2, 1);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    EXPECT_FALSE(ctx.run(*inst));
    EXPECT_NE(fx.diags.text().find("spin.sl:2: error: shader 'spin': a loop ran more than 1000 times"),
              std::string::npos)
        << fx.diags.text();
}

TEST(Vm, OutOfRangeIndexIsReported) {
    Fixture fx;
    auto inst = fx.instance(slo("surface", "idx",
                                {"oparam varying float x = 7", "local varying float[3] a", "const uniform float $i = 5"},
                                {"aref x a $i @0:9"}));
    TestGrid g(2, 1);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    EXPECT_EQ(outputOf(ctx, *inst, "x", g.n)[0], 0.0f);
    EXPECT_NE(fx.diags.text().find("idx.sl:9: warning: shader 'idx': array index out of range 0..2"),
              std::string::npos)
        << fx.diags.text();
}

TEST(Vm, UnknownAndDeferredFunctionsAreReportedAtLoad) {
    Fixture fx;
    auto sh = fx.system.loadText(slo("surface", "rt",
                                     {"global varying point P", "global varying vector I", "global varying color Ci"},
                                     {"trace Ci P I"}),
                                 "rt.slo");
    ASSERT_TRUE(sh);
    EXPECT_NE(fx.diags.text().find("shader 'rt' calls trace(), which need ray tracing or point clouds"),
              std::string::npos)
        << fx.diags.text();
    auto bad = fx.system.loadText(slo("surface", "bad", {"global varying color Ci"}, {"frobnicate Ci"}), "bad.slo");
    EXPECT_FALSE(bad);
    EXPECT_NE(fx.diags.text().find("unknown instruction 'frobnicate'"), std::string::npos);
}

TEST(Vm, ColorSpacesRoundTrip) {
    Fixture fx;
    auto inst = fx.instance(slo("surface", "cs",
                                {"global varying color Cs", "oparam varying color h = 0 0 0",
                                 "oparam varying color back = 0 0 0", "const uniform string $hsv = \"hsv\"",
                                 "const uniform string $rgb = \"rgb\""},
                                {"ctransform h $hsv Cs", "ctransform back $hsv $rgb h"}));
    ASSERT_TRUE(inst);
    TestGrid g(4, 4);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    auto back = outputOf(ctx, *inst, "back", g.n, 3);
    for (int c = 0; c < 3; ++c)
        for (int k = 0; k < g.n; ++k) EXPECT_NEAR(back[size_t(c * g.n + k)], g.comp(g.Cs, k, c), 1e-5f);
    // Pure red is hue 0, saturation 1, value 1.
    auto h = outputOf(ctx, *inst, "h", g.n, 3);
    int red = 3;   // u = 1, v = 0: Cs = (1, 0, 0.5)
    EXPECT_NEAR(h[size_t(2 * g.n + red)], 1.0f, 1e-6f);
}

TEST(Vm, RandomgridGivesOneColourPerGrid) {
    Fixture fx;
    auto inst = fx.instance(slo("surface", "rg", {"global varying color Ci", "temp uniform color $t0"},
                                {"randomgrid $t0", "assign Ci $t0"}));
    ASSERT_TRUE(inst);
    TestGrid g(8, 8);
    ShadingContext ctx(fx.system);
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    std::vector<float> first = g.Ci;
    for (int c = 0; c < 3; ++c)
        for (int k = 0; k < g.n; ++k) {
            EXPECT_EQ(first[size_t(c * g.n + k)], first[size_t(c * g.n)]);   // the same at every point
            EXPECT_GE(first[size_t(c * g.n + k)], 0.0f);
            EXPECT_LT(first[size_t(c * g.n + k)], 1.0f);
        }
    EXPECT_FALSE(first[0] == first[size_t(g.n)] && first[0] == first[size_t(2 * g.n)]);   // not a grey
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    EXPECT_EQ(g.Ci, first);   // the same grid again: the same colour (no hidden state)
    g.points.seed = 12345;    // another grid (the renderer seeds from the primitive and grid)
    ctx.beginBatch(g.points);
    ASSERT_TRUE(ctx.run(*inst));
    EXPECT_NE(g.Ci[0], first[0]);
}
