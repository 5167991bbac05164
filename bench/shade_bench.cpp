// Shading speed (issue 5, bench/shade): points per second of the VM running the standard
// plastic (shaders/plastic.sl) under the standard distantlight and ambientlight, against a
// hand-written C++ loop computing the same result in the same run; plus a noise-heavy shader
// (batched, and through the point-by-point path as its baseline) and a loop-heavy one.
// Grid sizes 16 to 4096. The shaders are compiled by the compiler at its default
// optimisation when the benchmark starts, so the figures are the VM's on what `shader`
// emits. Before timing, the plastic benchmarks check that the VM and the C++ loop
// agree, so the baseline cannot drift from the shader.
#include "libshade/compiler/compiler.h"
#include "libshade/vm/vm_test_util.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace ribbon;
using ribbon::test::TestGrid;
using ribbon::test::TestServices;

namespace {

// Six octaves of noise per point, the noise of q written as `call` (a shader named `name`).
std::string noisyShader(const char* name, const char* call) {
    return std::string("surface ") + name + R"((float octaves = 6)
{
    float sum = 0, scale = 1, i;
    point q = P * 2;
    for (i = 0; i < octaves; i += 1) {
        sum += scale * (float )" + call + R"( - 0.5);
        q *= 2;
        scale *= 0.5;
    }
    Ci = color(sum + 0.5);
}
)";
}
// The batched noise of a varying point, and its baseline: the same octaves through pnoise
// with no periods, the same values by the point-by-point path.
const std::string kNoisy = noisyShader("noisy", "noise(q)");
const std::string kNoisyByPoint = noisyShader("noisybypoint", "pnoise(q, point(0, 0, 0))");

// Arithmetic in loops: a uniform loop with a varying if inside, then a loop whose
// trip count varies per point (8 to 24 iterations) with a varying break.
const char* const kLoopy = R"(
surface loopy(float n = 16)
{
    float sum = 0, i, x;
    for (i = 0; i < n; i += 1) {
        x = s * i + t;
        if (x > 0.5 * i)
            sum += x;
        else
            sum -= 0.25 * x;
    }
    float k = 0;
    while (k < 8 + 16 * t) {
        sum = sum * 0.9 + k * s;
        if (sum > 1000)
            break;
        k += 1;
    }
    Ci = color(mod(sum, 1), k / 24, 0);
}
)";

struct World {
    TestServices services;
    DiagnosticList diags;
    ShadingSystem system{services, diags};

    std::shared_ptr<ShaderInstance> fromObject(const ShaderObject& object, const std::string& name) {
        auto sh = system.loadObject(object, name);
        if (!sh) fail(name);
        return system.instantiate(sh, {}, Matrix4());
    }
    std::shared_ptr<ShaderInstance> file(const std::string& name) {
        std::string path = std::string(RIBBON_SHADERS_DIR) + "/" + name + ".sl";
        CompileResult r = compileFile(path, CompileOptions(), diags);
        if (!r.ok || r.shaders.size() != 1) fail(path);
        return fromObject(r.shaders[0], path);
    }
    std::shared_ptr<ShaderInstance> source(const char* text, const std::string& name) {
        CompileResult r = compileSource(text, name + ".sl", CompileOptions(), diags);
        if (!r.ok || r.shaders.size() != 1) fail(name);
        return fromObject(r.shaders[0], name);
    }
    [[noreturn]] void fail(const std::string& what) {
        std::fprintf(stderr, "shade_bench: cannot load %s\n%s", what.c_str(), diags.text().c_str());
        std::abort();
    }
};

// A grid of n points: a side x (n / side) patch of a sphere facing the camera at the origin.
TestGrid makeGrid(int n) {
    int side = int(std::sqrt(double(n)));
    TestGrid g(side, n / side);
    for (int k = 0; k < g.n; ++k) {
        float u = g.u[size_t(k)], v = g.v[size_t(k)];
        Vec3 N = normalize(Vec3(u - 0.5f, v - 0.5f, -1));
        g.set3(g.N, k, N.x, N.y, N.z);
        g.set3(g.Ng, k, N.x, N.y, N.z);
        g.set3(g.P, k, N.x, N.y, N.z + 5);
        g.set3(g.I, k, N.x, N.y, N.z + 5);
    }
    return g;
}

// plastic.sl with its defaults (Ks 0.5, Kd 0.5, Ka 1, roughness 0.1, white highlight)
// under distantlight and ambientlight with theirs (intensity 1, white; the distant light
// travels along +z), written out by hand for this grid's layout.
void plasticByHand(TestGrid& g) {
    const int n = g.n;
    const float Ks = 0.5f, Kd = 0.5f, Ka = 1, roughness = 0.1f, ambient = 1;
    const Vec3 L(0, 0, -1);   // towards the light: -(to - from)
    const float* N = g.N.data();
    const float* I = g.I.data();
    const float* Ng = g.Ng.data();
    for (int k = 0; k < n; ++k) {
        Vec3 Nn = normalize(Vec3(N[k], N[n + k], N[2 * n + k]));
        Vec3 In(I[k], I[n + k], I[2 * n + k]);
        Vec3 Nf = dot(In, Vec3(Ng[k], Ng[n + k], Ng[2 * n + k])) > 0 ? -Nn : Nn;
        Vec3 V = -normalize(In);
        float nl = dot(Nf, L);
        float diff = 0, spec = 0;
        if (nl > 0) {
            diff = nl;
            spec = std::pow(std::fmax(0.0f, dot(Nf, normalize(L + V))), 1 / roughness);
        }
        for (int c = 0; c < 3; ++c) {
            size_t i = size_t(c * n + k);
            float Os = g.Os[i];
            g.Oi[i] = Os;
            g.Ci[i] = Os * (g.Cs[i] * (Ka * ambient + Kd * diff) + Ks * spec);
        }
    }
}

struct PlasticScene {
    World w;
    std::shared_ptr<ShaderInstance> plastic = w.file("plastic"), distant = w.file("distantlight"),
                                    ambient = w.file("ambientlight");
    TestGrid g;
    ShadingContext ctx{w.system};
    explicit PlasticScene(int n) : g(makeGrid(n)) { g.points.lights = {{distant.get()}, {ambient.get()}}; }
    void shade() {
        ctx.beginBatch(g.points);
        ctx.run(*plastic);
        ctx.endBatch();
    }
    // The VM and the hand-written loop give the same Ci (and some points are lit).
    void check() {
        shade();
        std::vector<float> vm = g.Ci;
        plasticByHand(g);
        float lit = 0;
        for (size_t i = 0; i < vm.size(); ++i) {
            lit = std::fmax(lit, g.Ci[i]);
            if (std::fabs(vm[i] - g.Ci[i]) > 1e-4f * std::fmax(1.0f, std::fabs(g.Ci[i]))) {
                std::fprintf(stderr, "shade_bench: VM plastic %g, C++ loop %g at %zu\n", double(vm[i]),
                             double(g.Ci[i]), i);
                std::abort();
            }
        }
        if (!(lit > 1.0f)) {
            std::fprintf(stderr, "shade_bench: the distant light lights nothing\n");
            std::abort();
        }
    }
};

void BM_PlasticVM(benchmark::State& state) {
    PlasticScene scene(int(state.range(0)));
    scene.check();
    for (auto _ : state) {
        scene.shade();
        benchmark::DoNotOptimize(scene.g.Ci.data());
    }
    state.SetItemsProcessed(state.iterations() * scene.g.n);
}

// The same plastic written by hand: the baseline the VM is measured against.
void BM_PlasticCpp(benchmark::State& state) {
    PlasticScene scene(int(state.range(0)));
    scene.check();
    for (auto _ : state) {
        plasticByHand(scene.g);
        benchmark::DoNotOptimize(scene.g.Ci.data());
    }
    state.SetItemsProcessed(state.iterations() * scene.g.n);
}

void runShader(benchmark::State& state, const char* source, const char* name) {
    World w;
    auto inst = w.source(source, name);
    TestGrid g = makeGrid(int(state.range(0)));
    ShadingContext ctx(w.system);
    for (auto _ : state) {
        ctx.beginBatch(g.points);
        if (!ctx.run(*inst)) w.fail(name);
        ctx.endBatch();
        benchmark::DoNotOptimize(g.Ci.data());
    }
    state.SetItemsProcessed(state.iterations() * g.n);
}

void BM_NoiseVM(benchmark::State& state) { runShader(state, kNoisy.c_str(), "noisy"); }
void BM_NoiseByPointVM(benchmark::State& state) { runShader(state, kNoisyByPoint.c_str(), "noisybypoint"); }
void BM_LoopVM(benchmark::State& state) { runShader(state, kLoopy, "loopy"); }

#define RIBBON_GRID_SIZES ->Arg(16)->Arg(64)->Arg(256)->Arg(1024)->Arg(4096)
BENCHMARK(BM_PlasticVM) RIBBON_GRID_SIZES;
BENCHMARK(BM_PlasticCpp) RIBBON_GRID_SIZES;
BENCHMARK(BM_NoiseVM) RIBBON_GRID_SIZES;
BENCHMARK(BM_NoiseByPointVM) RIBBON_GRID_SIZES;
BENCHMARK(BM_LoopVM) RIBBON_GRID_SIZES;

}  // namespace
