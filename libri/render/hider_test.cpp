// The REYES hider against analytic images: a Lambert sphere under a distant light, the
// covered area of a disk, thread-count independence, motion blur conserving area, a
// closed shutter, a wide filter that is not separable.
#include "libgeom/curves.h"
#include "libgeom/quadrics.h"
#include "libri/render/filters.h"
#include "libri/render/hider.h"
#include "libri/render/procedurals.h"
#include "libri/render/services.h"
#include "libshade/vm/vm_test_util.h"

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cmath>

using namespace ribbon;
using ribbon::test::slo;

namespace {

struct World {
    DiagnosticList diags;
    RenderServices services{diags};
    ShadingSystem shading{services, diags};
    Scene scene;

    std::shared_ptr<ShaderInstance> shader(const std::string& text, const ParamList& params = {}) {
        auto sh = shading.loadText(text, "test.slo");
        EXPECT_TRUE(sh) << diags.text();
        return sh ? shading.instantiate(sh, params, Matrix4()) : nullptr;
    }
    void add(std::shared_ptr<Surface> s, std::shared_ptr<ObjectAttributes> attr, std::vector<Matrix4> xf,
             std::vector<float> times = {}) {
        ScenePrimitive p;
        p.surfaces = {s};
        p.attributes = attr;
        p.dice.objectToCamera = std::move(xf);
        p.dice.times = std::move(times);
        p.id = int(scene.primitives.size());
        scene.primitives.push_back(std::move(p));
    }
    FrameBuffer render() {
        services.setCamera(scene.camera);
        Hider hider(scene, shading, diags);
        FrameBuffer fb;
        hider.render(fb);
        return fb;
    }
};


std::string matteShader() {
    return slo("surface", "lambert",
               {"global varying normal N", "global varying color Ci", "global varying color Oi",
                "temp varying normal $t0", "const uniform float $one = 1"},
               {"normalize $t0 N", "diffuse Ci $t0", "assign Oi $one"});
}

std::string distantLight() {
    return slo("light", "distant",
               {"param uniform float intensity = 1", "param uniform point to = 0 0 1", "global varying vector L",
                "global varying color Cl", "const uniform float $c0 = 0", "const uniform color $white = 1 1 1"},
               {"solar to $c0 -> 2", "mul Cl $white intensity"});
}

std::string constantShader() {
    return slo("surface", "white", {"global varying color Ci", "global varying color Oi", "const uniform float $one = 1"},
               {"assign Ci $one", "assign Oi $one"});
}

}  // namespace

TEST(Hider, LambertSphereMatchesTheAnalyticShading) {
    World w;

    Camera& cam = w.scene.camera;
    cam.xres = cam.yres = 64;
    cam.screen[0] = -1, cam.screen[1] = 1, cam.screen[2] = -1, cam.screen[3] = 1;
    cam.perspective = true;
    cam.fov = 30;
    w.scene.options.pixelSamples[0] = w.scene.options.pixelSamples[1] = 4;
    w.scene.options.filter.name = "box";
    w.scene.options.filter.width[0] = w.scene.options.filter.width[1] = 1;
    Vec3 d(0.3f, -0.4f, 1.0f);   // the light travels along d
    ParamList lp;
    Param to;
    to.name = Symbol("to");
    to.decl.type = ParamType::Point;
    to.decl.declared = true;
    to.floats = {d.x, d.y, d.z};
    lp.add(to);
    auto light = w.shader(distantLight(), lp);
    auto attr = std::make_shared<ObjectAttributes>();
    attr->surface = w.shader(matteShader());
    attr->lights = {light.get()};
    attr->shadingRate = 0.25f;
    attr->smoothShading = true;
    w.add(std::make_shared<Quadric>(Quadric::Kind::Sphere, std::vector<float>{1, -1, 1, 360}), attr,
          {Matrix4::translate({0, 0, 5})});
    FrameBuffer fb = w.render();
    ASSERT_TRUE(w.diags.empty()) << w.diags.text();
    Vec3 Ls = normalize(-d);
    float tanHalf = std::tan(radians(15.0f));
    int compared = 0;
    double worst = 0;
    for (int py = 0; py < 64; ++py)
        for (int px = 0; px < 64; ++px) {
            // Rays from the eye against the unit sphere at z = 5; pixels the silhouette
            // crosses (any corner misses, with a margin) are not compared.
            auto discriminant = [&](float fx, float fy, Vec3& dir) {
                float xs = -1 + 2 * fx / 64, ys = 1 - 2 * fy / 64;
                dir = normalize(Vec3(xs * tanHalf, ys * tanHalf, 1));
                float b = dot(dir, Vec3(0, 0, 5));
                return b * b - 24;
            };
            Vec3 dir;
            float edge = 1e9f;
            for (float cy : {0.0f, 1.0f})
                for (float cx : {0.0f, 1.0f}) edge = std::fmin(edge, discriminant(float(px) + cx, float(py) + cy, dir));
            if (edge < 0.01f) continue;
            // The box-filtered truth: the shading averaged over the pixel (8 x 8 points).
            double expect = 0;
            for (int sy = 0; sy < 8; ++sy)
                for (int sx = 0; sx < 8; ++sx) {
                    float disc = discriminant(float(px) + (float(sx) + 0.5f) / 8, float(py) + (float(sy) + 0.5f) / 8, dir);
                    float b = dot(dir, Vec3(0, 0, 5));
                    Vec3 P = dir * (b - std::sqrt(disc));
                    Vec3 N = normalize(P - Vec3(0, 0, 5));
                    expect += std::fmax(0.0f, dot(N, Ls)) / 64.0;
                }
            float got = fb.pixel(px, py)[0];
            worst = std::max(worst, std::fabs(double(got) - expect));
            ++compared;
            EXPECT_NEAR(fb.pixel(px, py)[3], 1.0f, 1e-5f) << px << "," << py;   // fully covered
        }
    EXPECT_GT(compared, 300);
    // Shading at micropolygon corners, interpolated: second-order error over half a pixel.
    EXPECT_LT(worst, 0.02) << "worst |shaded - analytic| over " << compared << " pixels";
}

namespace {

void orthoCamera(Camera& cam, int res) {
    cam.xres = cam.yres = res;
    cam.screen[0] = -1, cam.screen[1] = 1, cam.screen[2] = -1, cam.screen[3] = 1;
    cam.perspective = false;
}

// A 64 x 64 orthographic view of [-1, 1]^2 with samples x samples per pixel; returns
// the attributes of a white constant surface.
std::shared_ptr<ObjectAttributes> whiteOrtho(World& w, int samples) {
    orthoCamera(w.scene.camera, 64);
    w.scene.options.pixelSamples[0] = w.scene.options.pixelSamples[1] = samples;
    auto attr = std::make_shared<ObjectAttributes>();
    attr->surface = w.shader(constantShader());
    return attr;
}

double alphaSum(const FrameBuffer& fb) {
    double s = 0;
    for (int y = fb.y0; y < fb.y0 + fb.height; ++y)
        for (int x = fb.x0; x < fb.x0 + fb.width; ++x) s += fb.pixel(x, y)[3];
    return s;
}

}  // namespace

TEST(Hider, DiskCoverageIsItsArea) {
    World w;
    auto attr = whiteOrtho(w, 4);
    // A disk of radius 0.5 facing the camera: pi/4 of a unit square, 32 px per unit.
    w.add(std::make_shared<Quadric>(Quadric::Kind::Disk, std::vector<float>{0, 0.5f, 360}), attr,
          {Matrix4::translate({0.03f, -0.07f, 2})});
    FrameBuffer fb = w.render();
    double exact = kPi * 0.25 * 32 * 32;
    EXPECT_NEAR(alphaSum(fb), exact, exact * 0.005);
    // Sides 1 from behind: nothing (the disk faces +z, away from the camera).
    World back;
    orthoCamera(back.scene.camera, 64);
    auto one = std::make_shared<ObjectAttributes>(*attr);
    one->sides = 1;
    back.add(std::make_shared<Quadric>(Quadric::Kind::Disk, std::vector<float>{0, 0.5f, 360}), one,
             {Matrix4::translate({0, 0, 2})});
    EXPECT_EQ(alphaSum(back.render()), 0.0);
}

TEST(Hider, ThreadCountDoesNotChangeThePixels) {
    auto make = [](int threads) {
        World w;
        Camera& cam = w.scene.camera;
        cam.xres = 96, cam.yres = 64;
        cam.perspective = true;
        cam.fov = 40;
        w.scene.options.threads = threads;
        w.scene.options.bucketSize[0] = w.scene.options.bucketSize[1] = 8;
        auto attr = std::make_shared<ObjectAttributes>();
        for (int i = 0; i < 12; ++i)
            w.add(std::make_shared<Quadric>(Quadric::Kind::Sphere, std::vector<float>{0.4f, -0.4f, 0.4f, 360}), attr,
                  {Matrix4::translate({-2.2f + 0.4f * float(i), 0.3f * float(i % 3) - 0.3f, 6.0f + 0.1f * float(i)})});
        return w.render();
    };
    FrameBuffer a = make(1), b = make(2);
    ASSERT_EQ(a.data.size(), b.data.size());
    EXPECT_EQ(a.data, b.data);
    EXPECT_GT(alphaSum(a), 100.0);
}

TEST(Hider, MotionBlurConservesCoverage) {
    auto make = [](bool moving) {
        World w;
        orthoCamera(w.scene.camera, 64);
        w.scene.camera.shutter[0] = 0, w.scene.camera.shutter[1] = 1;
        w.scene.options.pixelSamples[0] = w.scene.options.pixelSamples[1] = 4;
        auto attr = std::make_shared<ObjectAttributes>();
        attr->surface = w.shader(constantShader());
        Matrix4 a = Matrix4::translate({-0.3f, 0, 2}), b = Matrix4::translate({moving ? 0.3f : -0.3f, 0, 2});
        w.add(std::make_shared<Quadric>(Quadric::Kind::Disk, std::vector<float>{0, 0.25f, 360}), attr, {a, b},
              {0, 1});
        return w.render();
    };
    FrameBuffer still = make(false), blur = make(true);
    double exact = kPi * 0.0625 * 32 * 32;
    EXPECT_NEAR(alphaSum(still), exact, exact * 0.01);
    EXPECT_NEAR(alphaSum(blur), exact, exact * 0.02);
    // The blurred disk is smeared along x: its centre row is partly covered far from it.
    EXPECT_GT(blur.pixel(40, 32)[3], 0.2f);
    EXPECT_LT(blur.pixel(40, 32)[3], 0.95f);
    EXPECT_EQ(still.pixel(45, 32)[3], 0.0f);
}

// Motion keys with the shutter closed (Shutter t t; 0 0 is the default): every sample
// sees the primitive where it is at time t, a sharp disk of the right area.
TEST(Hider, MotionKeysWithAClosedShutterRenderAtTheShutterTime) {
    for (float t : {0.0f, 0.5f}) {
        World w;
        auto attr = whiteOrtho(w, 4);
        w.scene.camera.shutter[0] = w.scene.camera.shutter[1] = t;
        w.add(std::make_shared<Quadric>(Quadric::Kind::Disk, std::vector<float>{0, 0.25f, 360}), attr,
              {Matrix4::translate({-0.3f, 0, 2}), Matrix4::translate({0.3f, 0, 2})}, {0, 1});
        FrameBuffer fb = w.render();
        double exact = kPi * 0.0625 * 32 * 32;
        EXPECT_NEAR(alphaSum(fb), exact, exact * 0.01) << "shutter " << t;
        const int centre = int(32 + 32 * (-0.3f + 0.6f * t));   // the disk's centre column
        EXPECT_EQ(fb.pixel(centre, 32)[3], 1.0f) << "shutter " << t;
        EXPECT_EQ(fb.pixel(centre - 10, 32)[3], 0.0f) << "shutter " << t;
        EXPECT_EQ(fb.pixel(centre + 10, 32)[3], 0.0f) << "shutter " << t;
    }
}

namespace {

// A procedural stand-in: makes one disk of radius 0.5 and counts its expansions.
class DiskProcedural : public DeferredPrimitive {
public:
    DiskProcedural(std::shared_ptr<const ObjectAttributes> attr, Matrix4 xf) : attr_(std::move(attr)), xf_(xf) {}
    void expand(float detail, int, std::vector<std::shared_ptr<const ScenePrimitive>>& out) const override {
        ++expansions;
        lastDetail = detail;
        auto p = std::make_shared<ScenePrimitive>();
        p->surfaces = {std::make_shared<Quadric>(Quadric::Kind::Disk, std::vector<float>{0, 0.5f, 360})};
        p->attributes = attr_;
        p->dice.objectToCamera = {xf_};
        p->id = 99;
        made = p;
        out.push_back(p);
    }
    mutable int expansions = 0;
    mutable float lastDetail = 0;
    mutable std::weak_ptr<const ScenePrimitive> made;

private:
    std::shared_ptr<const ObjectAttributes> attr_;
    Matrix4 xf_;
};

}  // namespace

// Deferred primitives expand once when on screen and never off screen or behind the
// eye; what they make is freed when the render is done with it.
TEST(Hider, DeferredPrimitivesExpandOnlyWhenSeen) {
    World w;
    auto attr = whiteOrtho(w, 4);
    std::vector<std::shared_ptr<DiskProcedural>> procs;
    for (Vec3 at : {Vec3(0.03f, -0.07f, 2), Vec3(5, 0, 2), Vec3(0, 0, -5)}) {
        Matrix4 xf = Matrix4::translate(at);
        auto d = std::make_shared<DiskProcedural>(attr, xf);
        procs.push_back(d);
        w.add(proceduralBoundSurface(Bound3(Vec3(-0.5f, -0.5f, 0), Vec3(0.5f, 0.5f, 0))), attr, {xf});
        w.scene.primitives.back().deferred = d;
    }
    w.scene.camera.nearClip = 0.1f;
    Hider hider(w.scene, w.shading, w.diags);
    w.services.setCamera(w.scene.camera);
    FrameBuffer fb;
    hider.render(fb);
    double exact = kPi * 0.25 * 32 * 32;
    EXPECT_NEAR(alphaSum(fb), exact, exact * 0.005);
    EXPECT_EQ(procs[0]->expansions, 1);
    EXPECT_NEAR(procs[0]->lastDetail, 32.0f * 32.0f, 1.0f);   // the bound's raster area
    EXPECT_EQ(procs[1]->expansions, 0);
    EXPECT_EQ(procs[2]->expansions, 0);
    EXPECT_EQ(hider.stats().proceduralsExpanded.load(), 1u);
    EXPECT_TRUE(procs[0]->made.expired());
}

// Points much smaller than a pixel are diced in batches; together they cover their
// discs' area (no overlap: one point per pixel cell).
TEST(Hider, TinyPointsCoverTheirDiscs) {
    World w;
    auto attr = whiteOrtho(w, 8);
    ParamList pl;
    Param P;
    P.name = Symbol("P");
    P.decl = {ParamClass::Vertex, ParamType::Point, 1, true};
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 48; ++x) P.floats.insert(P.floats.end(), {(float(x) - 23.5f) / 32, (float(y) - 23.5f) / 32, 0});
    pl.add(P);
    Param w0;
    w0.name = Symbol("constantwidth");
    w0.decl = {ParamClass::Constant, ParamType::Float, 1, true};
    w0.floats = {0.6f / 32};   // 0.6 px across
    pl.add(w0);
    SurfaceList out;
    std::string error;
    ObjectView view;
    view.perspective = false;
    ASSERT_TRUE(makePoints({&pl}, nullptr, view, out, error)) << error;
    w.add(out[0], attr, {Matrix4::translate({0, 0, 2})});
    FrameBuffer fb = w.render();
    double exact = 48 * 48 * kPi * 0.3 * 0.3;
    EXPECT_NEAR(alphaSum(fb), exact, exact * 0.03);
}

// The hider weighs samples by the two factors of a separable filter's table: their product
// must be the table's weight, inside the support, at its edges and outside it.
TEST(FilterTable, SeparableFactorsGiveTheTableWeights) {
    for (const char* name : {"box", "triangle", "gaussian", "sinc", "separable-catmull-rom", "mitchell", "disk"}) {
        ribbon::FilterTable table(ribbon::findPixelFilter(name), 3.0f, 2.0f);
        if (std::string(name) == "disk") {
            EXPECT_FALSE(table.separable()) << name;
            continue;
        }
        if (!table.separable()) continue;   // a radial form of the filter
        const float rx = table.radiusX(), ry = table.radiusY();
        float largest = 0;
        for (int j = -40; j <= 40; ++j)
            for (int i = -40; i <= 40; ++i) largest = std::max(largest, std::fabs(table.weight(rx * i / 37.0f, ry * j / 37.0f)));
        for (int j = -40; j <= 40; ++j)
            for (int i = -40; i <= 40; ++i) {
                const float dx = rx * float(i) / 37.0f, dy = ry * float(j) / 37.0f;
                EXPECT_NEAR(table.weightX(dx) * table.weightY(dy), table.weight(dx, dy), 2e-5f * largest)
                    << name << " at " << dx << ", " << dy;
            }
        for (float edge : {rx, -rx, std::nextafter(rx, 0.0f), std::nextafter(-rx, 0.0f)})
            EXPECT_EQ(table.weightX(edge) == 0, table.weight(edge, 0) == 0) << name << " at the edge " << edge;
    }
    EXPECT_TRUE(ribbon::FilterTable(ribbon::findPixelFilter("gaussian"), 2, 2).separable());
}

// A wide filter that is not separable (disk 24 x 24, a reach of 12 pixels) with 16 x 16
// samples over a white disk larger than the view and its margin: every pixel is white
// and opaque, and the filter's memory stays small (each 2-D weight serves one pixel once,
// so the hider does not keep (2 * 12 + 1)^3 rows of 256 weights per bucket: 640 MB).
TEST(Hider, WideFilterThatIsNotSeparable) {
    World w;
    orthoCamera(w.scene.camera, 16);
    w.scene.options.pixelSamples[0] = w.scene.options.pixelSamples[1] = 16;
    w.scene.options.filter.name = "disk";
    w.scene.options.filter.width[0] = w.scene.options.filter.width[1] = 24;
    w.scene.options.bucketSize[0] = w.scene.options.bucketSize[1] = 16;
    w.scene.options.threads = 1;
    auto attr = std::make_shared<ObjectAttributes>();
    attr->surface = w.shader(constantShader());
    ASSERT_FALSE(ribbon::FilterTable(ribbon::findPixelFilter("disk"), 24, 24).separable());
    rusage before{};
    getrusage(RUSAGE_SELF, &before);
    w.add(std::make_shared<Quadric>(Quadric::Kind::Disk, std::vector<float>{0, 6, 360}), attr,
          {Matrix4::translate({0, 0, 2})});
    FrameBuffer fb = w.render();
    rusage after{};
    getrusage(RUSAGE_SELF, &after);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            EXPECT_NEAR(fb.pixel(x, y)[0], 1.0f, 1e-5f) << x << ", " << y;
            EXPECT_NEAR(fb.pixel(x, y)[3], 1.0f, 1e-5f) << x << ", " << y;
        }
    EXPECT_LT(after.ru_maxrss - before.ru_maxrss, 150L * 1024) << "kB more at the peak";
}
