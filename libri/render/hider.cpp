#include "libri/render/hider.h"

#include "libgeom/elements.h"
#include "libri/render/filters.h"
#include "libshade/vm/vm_pvt.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <numeric>
#include <unordered_map>

namespace ribbon {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Four floats in one vector register (GCC and Clang vector extensions).
typedef float Lane4 __attribute__((vector_size(16)));

inline float rand01(uint64_t key) { return vm::hashToUnit(vm::hash64(key)); }
inline uint64_t pixelKey(int px, int py, int s, uint64_t salt) {
    return (uint64_t(uint32_t(px)) << 40) ^ (uint64_t(uint32_t(py)) << 18) ^ uint64_t(s) ^ (salt * 0x9e3779b97f4a7c15ull);
}

// A stratified permutation of 0..n-1 per pixel is (s * a + b) mod n with a coprime to
// n; different starting points give decorrelated permutations for time and lens.
int coprimeStep(int n, int from) {
    for (int a = from; a < from + 4 * n + 3; ++a)
        if (std::gcd(a, n) == 1) return a;
    return 1;
}

struct SampledGrid;

// The grids diced from the parts of a piece that forwardHidden passed on: each part
// covers some of the piece's buckets, so a grid that one part diced and shaded is kept
// here, by split path, for the others to sample instead of dicing it again.
struct ForwardShare {
    std::mutex mutex;
    std::unordered_map<uint64_t, std::shared_ptr<const SampledGrid>> grids;
    std::atomic<size_t>* liveGridBytes = nullptr;   // the hider's count, for the grids it frees
    ~ForwardShare();
};

// A piece of a primitive waiting in a bucket, with the bucket region it may still
// sample into (inclusive bucket coordinates).
struct PieceTask {
    SurfacePiece piece;
    const ScenePrimitive* prim = nullptr;
    std::shared_ptr<const ScenePrimitive> owner;   // a primitive a procedural made: kept while its pieces wait
    uint64_t path = 1;   // 1, then 2p / 2p+1 for the halves: stable ids for seeds and ties
    int rx0 = 0, rx1 = 0, ry0 = 0, ry1 = 0;
    float zmin = 0;
    Bound3 bound;           // camera space, with the displacement bound
    bool hasBound = false;
    std::shared_ptr<ForwardShare> share;   // set once a part of it was passed on
};

// A shaded grid ready for sampling: raster positions at each motion time, colours,
// opacities and output variables per vertex.
struct SampledGrid {
    int nu = 0, nv = 0;
    std::vector<std::vector<float>> x, y, z;   // per motion time
    std::vector<float> times;
    std::vector<float> C, O;                   // 3n each
    std::vector<float> aov;                    // aovFloats x n, component-major per channel
    std::vector<float> coc;                    // circle of confusion per vertex (DOF)
    std::vector<uint8_t> visible;              // per micropolygon
    // Blocks of up to kBlock x kBlock micropolygons with their raster bound (over every
    // motion time and lens position) and nearest depth: a block behind the opaque samples
    // of a bucket is skipped whole (and a grid all of whose blocks are is not shaded).
    struct Block {
        int i0, i1, j0, j1;                    // micropolygon range [i0, i1) x [j0, j1)
        float xmin, xmax, ymin, ymax, zmin;
    };
    static constexpr int kBlock = 4;
    std::vector<Block> blocks;
    bool cullHidden = false;                   // blocks may be culled (not "midpoint")
    bool smooth = false, matte = false;
    // A trimmed surface (NuPatch with TrimCurve) tests every sample at its (u, v).
    std::shared_ptr<const Surface> trim;
    std::vector<float> u, v;
    uint32_t id = 0;                           // the primitive's
    uint64_t path = 1;                         // the piece's split path: with id, unique
    int bx0 = 0, bx1 = 0, by0 = 0, by1 = 0;    // the buckets its raster bound reaches
    bool counted = false;                      // its bytes are in the hider's live count
    size_t bytes() const {
        size_t f = C.size() + O.size() + aov.size() + coc.size();
        for (auto& v : x) f += v.size() * 3;
        return f * sizeof(float) + visible.size() + blocks.size() * sizeof(Block);
    }
};

ForwardShare::~ForwardShare() {
    for (const auto& [path, g] : grids)
        if (g.use_count() == 1 && g->counted) liveGridBytes->fetch_sub(g->bytes());
}

// What a sample keeps of its nearest opaque point besides the depth: valid only where the
// depth is finite. Positions and depths are arrays of their own (Hider::Impl::Buffer), so
// the visibility test of a micropolygon reads 12 bytes a sample, not the whole record.
struct SampleHit {
    float C[3];
    int aov;        // offset of the point's outputs in the aov pool
    bool matte;
};

// A transparent visible point. `reach` is the depth range of the micropolygon that made
// it and `front` the micropolygon's winding on the screen: two points of one primitive
// with the same winding whose depths are within their reaches of each other are the same
// surface point, taken twice by a sample on a seam (see resolveSample).
struct TransNode {
    float z;
    float C[3], O[3];
    uint32_t id;
    int next;
    int aov;
    float reach;
    bool matte;
    bool front;
};

struct BucketState {
    std::mutex mutex;
    std::vector<PieceTask> pieces;
    std::vector<std::shared_ptr<const SampledGrid>> grids;
    std::atomic<int> waiting{0};
};

}  // namespace

struct Hider::Impl {
    // Adds the thread time of a scope to one phase of the statistics.
    struct PhaseTimer {
        std::atomic<uint64_t>* total;
        std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
        explicit PhaseTimer(std::atomic<uint64_t>& t) : total(&t) {}
        PhaseTimer(const PhaseTimer&) = delete;
        PhaseTimer& operator=(const PhaseTimer&) = delete;
        // Ends the phase early (once).
        void stop() {
            if (!total) return;
            auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start);
            total->fetch_add(uint64_t(ns.count()), std::memory_order_relaxed);
            total = nullptr;
        }
        ~PhaseTimer() { stop(); }
    };
    PhaseTimer timer(RenderStats::Phase p) { return PhaseTimer(stats.phaseNanos[p]); }

    const Scene& scene;
    ShadingSystem& shading;
    DiagnosticSink& diags;
    RenderStats& stats;
    Camera cam;   // the scene's, with its derived values prepared
    const RenderOptions& opt;
    FilterTable filter;
    int cx0, cx1, cy0, cy1;        // crop window pixels
    int bw, bh, nbx, nby;          // bucket size and count
    int margin;                    // filter margin in pixels
    int sx, sy, spp;
    int timeStep, lensStep;
    float nearZ, farZ;
    // Perspective: points nearer than eyeZ cannot be projected, so a piece crossing it is
    // eye-split. A piece that only crosses the near clipping plane is diced as usual and
    // its samples nearer than nearZ are dropped (orthographic: eyeZ is -infinity).
    float eyeZ;
    bool motion;                   // shutter open < close
    // Hider "hidden" "depthfilter": min (the default), max, average or midpoint.
    enum class DepthFilter { Min, Max, Average, Midpoint } depthFilter;
    bool midpoint;                 // depthFilter == Midpoint
    std::vector<std::unique_ptr<BucketState>> buckets;
    std::vector<FrameBuffer::Channel> aovs;   // shader outputs the displays want
    int aovFloats = 0;
    FrameBuffer* out = nullptr;
    tbb::enumerable_thread_specific<std::unique_ptr<ShadingContext>> contexts;
    struct BufferSlot;
    tbb::enumerable_thread_specific<std::unique_ptr<BufferSlot>> buffers;
    std::mutex warnMutex;
    std::vector<int> eyeWarned;    // primitives warned about eye splits
    std::atomic<int> finished{0};
    std::atomic<size_t> liveGridBytes{0};
    void (*progress)(int, void*) = nullptr;
    void* progressUser = nullptr;
    int lastPercent = -1;

    Impl(const Scene& s, ShadingSystem& sh, DiagnosticSink& d, RenderStats& st)
        : scene(s), shading(sh), diags(d), stats(st), cam(prepared(s.camera)), opt(s.options),
          filter(findPixelFilter(opt.filter.name) ? findPixelFilter(opt.filter.name) : findPixelFilter("gaussian"),
                 opt.filter.width[0], opt.filter.width[1]) {}

    static Camera prepared(Camera c) {
        c.prepare();
        return c;
    }

    ShadingContext& shadingContext() {
        auto& c = contexts.local();
        if (!c) c = std::make_unique<ShadingContext>(shading);
        return *c;
    }

    // Bucket index range covering a raster rectangle [x0, x1] x [y0, y1] (inclusive
    // pixels), with the filter margin: a bucket samples its pixels plus the margin.
    bool bucketRange(float x0, float x1, float y0, float y1, int& bx0, int& bx1, int& by0, int& by1) const {
        float lo_x = x0 - float(margin) - 1, hi_x = x1 + float(margin) + 1;
        float lo_y = y0 - float(margin) - 1, hi_y = y1 + float(margin) + 1;
        if (hi_x < float(cx0) || lo_x >= float(cx1) || hi_y < float(cy0) || lo_y >= float(cy1)) return false;
        bx0 = std::max(0, int(std::floor((lo_x - float(cx0)) / float(bw))));
        bx1 = std::min(nbx - 1, int(std::floor((hi_x - float(cx0)) / float(bw))));
        by0 = std::max(0, int(std::floor((lo_y - float(cy0)) / float(bh))));
        by1 = std::min(nby - 1, int(std::floor((hi_y - float(cy0)) / float(bh))));
        return bx0 <= bx1 && by0 <= by1;
    }

    void push(int bx, int by, PieceTask&& t) {
        BucketState& b = *buckets[size_t(by * nbx + bx)];
        std::lock_guard<std::mutex> lock(b.mutex);
        b.pieces.push_back(std::move(t));
    }

    // --- per bucket ------------------------------------------------------------------

    struct Buffer {
        int px0, py0, pw, ph;     // pixel region (bucket plus margin)
        // Per sample, pixel by pixel with spp samples each: the raster position (a
        // pixel's spp x positions, then its y positions), the nearest opaque depth, what that point left (valid where the depth is
        // finite) and the head of the transparent list (-1 none). With motion or depth of
        // field, `when` holds time, lens u and lens v; with the "midpoint" depth filter,
        // `second` the nearest depth behind the opaque one.
        std::vector<float> xy;
        std::vector<float> depth;
        std::vector<SampleHit> hit;
        std::vector<int> trans;
        std::vector<float> when;
        std::vector<float> second;
        std::vector<uint64_t> hashes;    // one pixel's sample hashes (scratch)
        std::vector<float> pixelDepth;   // per pixel: farthest opaque depth of its samples
        std::vector<uint8_t> depthStale; // per pixel: pixelDepth must be recomputed
        uint64_t hits = 0;               // samples that took a visible point
        std::vector<uint8_t> touched;    // per pixel: some sample has a visible point
        std::vector<float> acc;          // filtered sums per bucket pixel (scratch)
        std::vector<float> wsum;         // their filter weights (scratch)
        std::vector<uint8_t> needed;     // per pixel: its samples are filtered (scratch)
        std::vector<float> values;       // the same: its samples' resolved values (scratch)
        std::vector<Lane4> lanes;        // one pixel's sums, in four lanes (scratch)
        std::vector<float> weights;      // per pixel of a ring of rows: its samples' separable filter weights (scratch)
        std::vector<TransNode> nodes;
        std::vector<float> aovPool;
        int bucketX0, bucketX1, bucketY0, bucketY1;   // the bucket's own pixels
    };
    // One sample buffer per thread, reused bucket after bucket.
    struct BufferSlot {
        Buffer buffer;
    };

    void initBuffer(Buffer& b, int bx, int by) const {
        b.bucketX0 = cx0 + bx * bw;
        b.bucketX1 = std::min(cx1, b.bucketX0 + bw);
        b.bucketY0 = cy0 + by * bh;
        b.bucketY1 = std::min(cy1, b.bucketY0 + bh);
        b.px0 = b.bucketX0 - margin;
        b.py0 = b.bucketY0 - margin;
        b.pw = b.bucketX1 - b.bucketX0 + 2 * margin;
        b.ph = b.bucketY1 - b.bucketY0 + 2 * margin;
        const size_t pixels = size_t(b.pw) * size_t(b.ph), ns = pixels * size_t(spp);
        const bool dof = cam.depthOfField(), timed = motion || dof;
        b.xy.resize(2 * ns + QuadSetup::Row::kWidth);   // a row test reads past a pixel's last sample
        b.depth.assign(ns + QuadSetup::Row::kWidth, kInf);   // a row test reads past a pixel's last depth
        b.hit.resize(ns);
        b.trans.assign(ns, -1);
        if (timed) b.when.resize(3 * ns);
        if (midpoint) b.second.assign(ns, kInf);
        b.pixelDepth.assign(pixels, kInf);
        b.depthStale.assign(pixels, 0);
        b.hits = 0;
        b.nodes.clear();
        b.aovPool.clear();
        b.touched.assign(pixels, 0);
        float t0 = cam.shutter[0], t1 = cam.shutter[1];
        const float inv16 = 1.0f / 65536.0f, inv8 = 1.0f / 256.0f;
        const bool jitter = opt.jitter;   // else every sample sits at its stratum's centre
        b.hashes.resize(size_t(spp));
        size_t k = 0;
        for (int j = 0; j < b.ph; ++j)
            for (int i = 0; i < b.pw; ++i) {
                int px = b.px0 + i, py = b.py0 + j;
                uint64_t pk = timed ? vm::hash64(pixelKey(px, py, 0, 77)) : 0;
                int toff = int(pk % uint64_t(spp)), loff = int((pk >> 32) % uint64_t(spp));
                float* xs = &b.xy[2 * k];   // the pixel's x positions, then its y positions
                float* ys = xs + spp;
                // One hash per sample: 16 bits each for the x and y jitter and the time, 8
                // bits each for the lens position inside its stratum.
                uint64_t* hs = &b.hashes[0];
                for (int s = 0; s < spp; ++s) hs[s] = vm::hash64(pixelKey(px, py, s, 1));
                for (int iy = 0, s = 0; iy < sy; ++iy)
                    for (int ix = 0; ix < sx; ++ix, ++s) {
                        const uint64_t h = hs[s];
                        const float jx = jitter ? (float(h & 0xffffu) + 0.5f) * inv16 : 0.5f;
                        const float jy = jitter ? (float((h >> 16) & 0xffffu) + 0.5f) * inv16 : 0.5f;
                        xs[s] = float(px) + (float(ix) + jx) / float(sx);
                        ys[s] = float(py) + (float(iy) + jy) / float(sy);
                    }
                if (!timed) {
                    k += size_t(spp);
                    continue;
                }
                for (int s = 0; s < spp; ++s, ++k) {
                    uint64_t h = hs[s];
                    float* w = &b.when[3 * k];
                    w[0] = t0;
                    if (motion) {
                        int ts = (s * timeStep + toff) % spp;
                        float tj = opt.jitter ? (float((h >> 32) & 0xffffu) + 0.5f) * inv16 : 0.5f;
                        w[0] = t0 + (t1 - t0) * (float(ts) + tj) / float(spp);
                    }
                    w[1] = w[2] = 0;
                    if (dof) {
                        int ls = (s * lensStep + loff) % spp;
                        float a = (float(ls % sx) + (float((h >> 48) & 0xffu) + 0.5f) * inv8) / float(sx) * 2 - 1;
                        float c = (float(ls / sx) + (float((h >> 56) & 0xffu) + 0.5f) * inv8) / float(sy) * 2 - 1;
                        // Concentric square-to-disk mapping.
                        float r, phi;
                        if (a == 0 && c == 0) {
                            r = 0, phi = 0;
                        } else if (std::fabs(a) > std::fabs(c)) {
                            r = a, phi = (kPi / 4) * (c / a);
                        } else {
                            r = c, phi = (kPi / 2) - (kPi / 4) * (a / c);
                        }
                        w[1] = r * std::cos(phi);
                        w[2] = r * std::sin(phi);
                    }
                }
            }
    }

    // The farthest opaque depth over the buffer pixels a raster rectangle touches:
    // geometry entirely behind it is hidden in this bucket.
    // Pixel depths are brought up to date here, not at every sample insertion.
    float occluderDepth(Buffer& b, float x0, float x1, float y0, float y1) const {
        int i0 = std::max(0, floorToInt(x0) - b.px0), i1 = std::min(b.pw - 1, floorToInt(x1) - b.px0);
        int j0 = std::max(0, floorToInt(y0) - b.py0), j1 = std::min(b.ph - 1, floorToInt(y1) - b.py0);
        if (i0 > i1 || j0 > j1) return kInf;
        float d = 0;
        for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i) {
                size_t p = size_t(j) * size_t(b.pw) + size_t(i);
                if (b.depthStale[p]) {
                    const float* first = &b.depth[p * size_t(spp)];
                    float far = 0;
                    for (int s = 0; s < spp; ++s) far = std::max(far, first[s]);
                    b.pixelDepth[p] = far;
                    b.depthStale[p] = 0;
                }
                d = std::max(d, b.pixelDepth[p]);
                if (d == kInf) return d;
            }
        return d;
    }

    // The "midpoint" depth filter's second surface: a hit at `z` behind sample k's
    // nearest opaque one. A hit at the same depth (within 1e-4 of it, relative) is the same
    // surface seen twice, where the sample lies on the edge shared by two micropolygons or
    // two grids, and is not a second surface.
    void noteBehind(Buffer& b, size_t k, float z) const {
        if (!midpoint) return;
        float o = b.depth[k];
        if (z > o + 1e-4f * std::fabs(o)) b.second[k] = std::min(b.second[k], z);
    }

    // Where a micropolygon lies for the seam test of transparent points: its depth range
    // and its winding on the screen.
    struct MicropolygonShape {
        float reach;
        bool front;
    };
    static MicropolygonShape shapeOf(const float* ax, const float* ay, const float* az) {
        float zmin = std::min(std::min(az[0], az[1]), std::min(az[2], az[3]));
        float zmax = std::max(std::max(az[0], az[1]), std::max(az[2], az[3]));
        float winding = (ax[2] - ax[0]) * (ay[3] - ay[1]) - (ay[2] - ay[0]) * (ax[3] - ax[1]);
        return {zmax - zmin, winding >= 0};
    }

    // A visible point at depth z for sample k (of buffer pixel `pixel`), nearer than its
    // nearest opaque point.
    void insert(Buffer& b, size_t k, size_t pixel, float z, const float* C, const float* O, uint32_t id,
                const float* aovValues, bool matte, MicropolygonShape shape) {
        bool opaque = O[0] >= opt.opacityThreshold[0] && O[1] >= opt.opacityThreshold[1] &&
                      O[2] >= opt.opacityThreshold[2];
        if (z >= b.depth[k]) {
            noteBehind(b, k, z);
            return;
        }
        ++b.hits;
        b.touched[pixel] = 1;
        if (opaque) {
            float old = b.depth[k];
            b.depth[k] = z;
            noteBehind(b, k, old);
            SampleHit& h = b.hit[k];
            h.C[0] = C[0], h.C[1] = C[1], h.C[2] = C[2];
            h.matte = matte;
            if (aovFloats) {
                // The first opaque point of the sample takes a place in the pool.
                if (old == kInf) {
                    h.aov = int(b.aovPool.size());
                    b.aovPool.resize(b.aovPool.size() + size_t(aovFloats));
                }
                std::memcpy(&b.aovPool[size_t(h.aov)], aovValues, sizeof(float) * size_t(aovFloats));
            }
            b.depthStale[pixel] = 1;
            return;
        }
        TransNode n;
        n.z = z;
        for (int c = 0; c < 3; ++c) n.C[c] = C[c], n.O[c] = O[c];
        n.id = id;
        n.next = b.trans[k];
        n.matte = matte;
        n.reach = shape.reach;
        n.front = shape.front;
        n.aov = -1;
        if (aovFloats) {
            n.aov = int(b.aovPool.size());
            b.aovPool.insert(b.aovPool.end(), aovValues, aovValues + aovFloats);
        }
        b.trans[k] = int(b.nodes.size());
        b.nodes.push_back(n);
    }
    void sampleGrid(Buffer& b, const SampledGrid& g) {
        int nu = g.nu, nv = g.nv, n = nu * nv;
        bool moving = g.x.size() > 1;
        bool dof = !g.coc.empty();
        // With the shutter closed (open == close), a moving grid is where it is at the
        // shutter time for every sample (and the samples have no times of their own).
        const bool still = (!moving || !motion) && !dof;
        const bool clipping = !cam.clipPlanes.empty();
        float Cm[3], Om[3];
        std::vector<float> Am(size_t(std::max(aovFloats, 1)));
        float bx0 = float(b.px0), by0 = float(b.py0), bx1 = float(b.px0 + b.pw), by1 = float(b.py0 + b.ph);
        float maxCoc = 0;
        if (dof)
            for (float c : g.coc) maxCoc = std::max(maxCoc, std::fabs(c));
        QuadSetup::Row row;
        // The row test drops samples with a nearer opaque point, except for the "midpoint"
        // depth filter, which notes the surface behind (in hit()).
        const float* depthLimit = midpoint ? nullptr : b.depth.data();
        for (const SampledGrid::Block& blk : g.blocks) {
            if (blk.xmax < bx0 || blk.xmin >= bx1 || blk.ymax < by0 || blk.ymin >= by1) continue;
            if (g.cullHidden && blk.zmin > occluderDepth(b, blk.xmin, blk.xmax, blk.ymin, blk.ymax)) continue;
          for (int j = blk.j0; j < blk.j1; ++j)
            for (int i = blk.i0; i < blk.i1; ++i) {
                int mp = j * (nu - 1) + i;
                if (!g.visible[size_t(mp)]) continue;
                int vi[4] = {j * nu + i, j * nu + i + 1, (j + 1) * nu + i + 1, (j + 1) * nu + i};   // a b c d
                float xmin = kInf, xmax = -kInf, ymin = kInf, ymax = -kInf;
                for (size_t t = 0; t < g.x.size(); ++t)
                    for (int k = 0; k < 4; ++k) {
                        float x = g.x[t][size_t(vi[k])], y = g.y[t][size_t(vi[k])];
                        xmin = std::min(xmin, x), xmax = std::max(xmax, x);
                        ymin = std::min(ymin, y), ymax = std::max(ymax, y);
                    }
                if (dof) {
                    xmin -= maxCoc, xmax += maxCoc, ymin -= maxCoc, ymax += maxCoc;
                }
                if (xmax < bx0 || xmin >= bx1 || ymax < by0 || ymin >= by1) continue;
                // Constant shading: the micropolygon's colour is the mean of its corners,
                // worked out at its first visible sample.
                bool averaged = g.smooth;
                auto average = [&] {
                    averaged = true;
                    for (int c = 0; c < 3; ++c) {
                        Cm[size_t(c)] = 0.25f * (g.C[size_t(c * n + vi[0])] + g.C[size_t(c * n + vi[1])] +
                                                 g.C[size_t(c * n + vi[2])] + g.C[size_t(c * n + vi[3])]);
                        Om[size_t(c)] = 0.25f * (g.O[size_t(c * n + vi[0])] + g.O[size_t(c * n + vi[1])] +
                                                 g.O[size_t(c * n + vi[2])] + g.O[size_t(c * n + vi[3])]);
                    }
                    for (int c = 0; c < aovFloats; ++c)
                        Am[size_t(c)] = 0.25f * (g.aov[size_t(c * n + vi[0])] + g.aov[size_t(c * n + vi[1])] +
                                                 g.aov[size_t(c * n + vi[2])] + g.aov[size_t(c * n + vi[3])]);
                };
                int pi0 = std::max(b.px0, floorToInt(xmin)), pi1 = std::min(b.px0 + b.pw - 1, floorToInt(xmax));
                int pj0 = std::max(b.py0, floorToInt(ymin)), pj1 = std::min(b.py0 + b.ph - 1, floorToInt(ymax));
                float ax[4] = {0, 0, 0, 0}, ay[4] = {0, 0, 0, 0}, az[4] = {0, 0, 0, 0};
                // The corners at time tt, moved by the lens position (lu, lv).
                auto corners = [&](float tt, float lu, float lv) __attribute__((always_inline)) {
                    size_t k0 = 0;
                    while (k0 + 2 < g.times.size() && tt > g.times[k0 + 1]) ++k0;
                    size_t k1 = moving ? std::min(k0 + 1, g.x.size() - 1) : 0;
                    float f = 0;
                    if (moving && g.times.size() > k0 + 1 && g.times[k1] > g.times[k0])
                        f = clampf((tt - g.times[k0]) / (g.times[k1] - g.times[k0]), 0, 1);
                    for (int k = 0; k < 4; ++k) {
                        size_t v = size_t(vi[k]);
                        ax[k] = g.x[k0][v] + f * (g.x[k1][v] - g.x[k0][v]);
                        ay[k] = g.y[k0][v] + f * (g.y[k1][v] - g.y[k0][v]);
                        az[k] = g.z[k0][v] + f * (g.z[k1][v] - g.z[k0][v]);
                        if (dof) {
                            ax[k] += lu * g.coc[v];
                            ay[k] += lv * g.coc[v];
                        }
                    }
                };
                QuadSetup quad{};
                if (still) {
                    if (moving) {
                        corners(cam.shutter[0], 0, 0);
                    } else {
                        for (int k = 0; k < 4; ++k)
                            ax[k] = g.x[0][size_t(vi[k])], ay[k] = g.y[0][size_t(vi[k])], az[k] = g.z[0][size_t(vi[k])];
                    }
                    quad.set(ax, ay);
                }
                // A sample si at (sxr, syr) inside the micropolygon at depth z, with the
                // weights w of its corners (needed for trims, smooth shading and a moving
                // or defocused micropolygon): depth, trim and clipping tests, then the
                // visible point.
                auto hit = [&](size_t si, float sxr, float syr, const float* w, float z, size_t pixel) __attribute__((always_inline)) {
                    if (g.trim) {
                        float u = 0, v = 0;
                        for (int k = 0; k < 4; ++k) u += w[k] * g.u[size_t(vi[k])], v += w[k] * g.v[size_t(vi[k])];
                        if (g.trim->trimmedAway(u, v)) return;
                    }
                    if (z < nearZ || z > farZ || z >= b.depth[si]) {
                        if (z >= b.depth[si]) noteBehind(b, si, z);
                        return;
                    }
                    if (clipping) {
                        // The surface point this sample sees (without its lens shift).
                        float x = sxr, y = syr;
                        if (dof)
                            for (int c = 0; c < 4; ++c) {
                                float r = w[c] * g.coc[size_t(vi[c])];
                                x -= b.when[3 * si + 1] * r, y -= b.when[3 * si + 2] * r;
                            }
                        if (cam.clipped(cam.fromRaster(x, y, z))) return;
                    }
                    if (!averaged) average();
                    const float *Cp = Cm, *Op = Om, *Ap = Am.data();
                    float Cs[3], Os[3];
                    if (g.smooth) {
                        for (int c = 0; c < 3; ++c) {
                            Cs[c] = Os[c] = 0;
                            for (int k = 0; k < 4; ++k) {
                                Cs[c] += w[k] * g.C[size_t(c * n + vi[k])];
                                Os[c] += w[k] * g.O[size_t(c * n + vi[k])];
                            }
                        }
                        for (int c = 0; c < aovFloats; ++c) {
                            float a = 0;
                            for (int k = 0; k < 4; ++k) a += w[k] * g.aov[size_t(c * n + vi[k])];
                            Am[size_t(c)] = a;
                        }
                        Cp = Cs, Op = Os;
                    }
                    insert(b, si, pixel, z, Cp, Op, g.id, Ap, g.matte, shapeOf(ax, ay, az));
                };
                for (int py = pj0; py <= pj1; ++py)
                    for (int px = pi0; px <= pi1; ++px) {
                        size_t pixel = size_t(py - b.py0) * size_t(b.pw) + size_t(px - b.px0);
                        const size_t first = pixel * size_t(spp);
                        const float* xs = &b.xy[2 * first];
                        const float* ys = xs + spp;
                        if (!still) {
                            for (int s = 0; s < spp; ++s) {
                                // Vertices at the sample's time, moved by its lens position.
                                const size_t si = first + size_t(s);
                                const float* when = &b.when[3 * si];
                                corners(when[0], when[1], when[2]);
                                quad.set(ax, ay);
                                if (!quad.test(xs + s, ys + s, 1, row, az, nullptr, -kInf, kInf)) continue;
                                const float w[4] = {row.w[0][0], row.w[1][0], row.w[2][0], row.w[3][0]};
                                hit(si, xs[s], ys[s], w, row.z[0], pixel);
                            }
                            continue;
                        }
                        // Samples are stratified: sample (ix, iy) lies in sub-cell (ix, iy) of
                        // an sx x sy split of its pixel, so only the rows and columns of
                        // sub-cells the bound touches are tested, a row at a time.
                        int ix0 = std::max(0, int((xmin - float(px)) * float(sx)));
                        int ix1 = std::min(sx - 1, int((xmax - float(px)) * float(sx)));
                        int iy0 = std::max(0, int((ymin - float(py)) * float(sy)));
                        int iy1 = std::min(sy - 1, int((ymax - float(py)) * float(sy)));
                        for (int iy = iy0; iy <= iy1; ++iy)
                            for (int c0 = ix0; c0 <= ix1; c0 += QuadSetup::Row::kWidth) {
                                const int s0 = iy * sx + c0, count = std::min(QuadSetup::Row::kWidth, ix1 + 1 - c0);
                                if (!quad.test(xs + s0, ys + s0, count, row, az, depthLimit ? depthLimit + first + s0 : nullptr,
                                               nearZ, farZ))
                                    continue;
                                for (int c = 0; c < count; ++c) {
                                    if (!row.in[c]) continue;
                                    const float w[4] = {row.w[0][c], row.w[1][c], row.w[2][c], row.w[3][c]};
                                    hit(first + size_t(s0 + c), xs[s0 + c], ys[s0 + c], w, row.z[c], pixel);
                                }
                            }
                    }
            }
        }
    }

    // A micropolygon's two triangles (a b c and a c d) as edge functions, set up once for
    // all the samples that test it. Each edge is evaluated from its lexicographically
    // smaller end, relative to that end: two micropolygons (or the two triangles) that
    // share an edge compute bit-identical values for it at a sample, so a sample near a
    // shared edge is inside one of them whatever the rounding (no pinholes between
    // micropolygons, which displaced, folded grids would otherwise show).
    struct QuadSetup {
        struct Edge {
            float ox, oy, dx, dy, sign;
        };
        Edge e[5];   // 0-1, 1-2, 2-0 (the diagonal), 2-3, 3-0
        void set(const float* ax, const float* ay) {
            const int ends[5][2] = {{0, 1}, {1, 2}, {2, 0}, {2, 3}, {3, 0}};
            for (int k = 0; k < 5; ++k) {
                int i = ends[k][0], j = ends[k][1];
                bool iFirst = ax[i] < ax[j] || (ax[i] == ax[j] && ay[i] <= ay[j]);
                float ox = iFirst ? ax[i] : ax[j], oy = iFirst ? ay[i] : ay[j];
                float qx = iFirst ? ax[j] : ax[i], qy = iFirst ? ay[j] : ay[i];
                e[k] = {ox, oy, qx - ox, qy - oy, iFirst ? 1.0f : -1.0f};
            }
        }
        // The edge values and depths of a row of samples, computed together (the loop
        // vectorises), and which of them are inside and nearer than a limit.
        struct Row {
            static constexpr int kWidth = 4;
            float w[4][kWidth];   // corner weights
            float z[kWidth];
            int32_t in[kWidth];
        };
        // m ? a : b, as a bitwise select (keeps a loop branch-free).
        static float select(int32_t m, float a, float b) {
            uint32_t ua, ub;
            std::memcpy(&ua, &a, 4), std::memcpy(&ub, &b, 4);
            const uint32_t pick = 0u - uint32_t(m), bits = (ua & pick) | (ub & ~pick);
            float out;
            std::memcpy(&out, &bits, 4);
            return out;
        }
        // Tests the first `count` (<= Row::kWidth) samples at xs, ys against the quad with
        // corner depths az: inside one of its triangles (a b c first; inside a triangle is
        // all three edge values of the sign of their sum), at a depth in [nearZ, farZ] and,
        // unless limit is null, nearer than limit[c]. True if any passes. Reads
        // Row::kWidth values at each (the buffers are padded). The one test of a sample
        // against a micropolygon, still or moving.
        bool test(const float* xs, const float* ys, int count, Row& r, const float* az, const float* limit,
                  float nearZ, float farZ) const {
            static const float kNoLimit[Row::kWidth] = {kInf, kInf, kInf, kInf};   // a null limit
            if (!limit) limit = kNoLimit;
            for (int c = 0; c < Row::kWidth; ++c) {
                const float x = xs[c], y = ys[c];
                float v[5];
                for (int k = 0; k < 5; ++k) v[k] = e[k].sign * (e[k].dx * (y - e[k].oy) - e[k].dy * (x - e[k].ox));
                const float d1 = v[1] + v[2] + v[0], d2 = v[3] + v[4] - v[2];
                const int32_t abc = ((d1 > 0) & (v[1] >= 0) & (v[2] >= 0) & (v[0] >= 0)) |
                                    ((d1 < 0) & (v[1] <= 0) & (v[2] <= 0) & (v[0] <= 0));
                const int32_t acd = ((d2 > 0) & (v[3] >= 0) & (v[4] >= 0) & (-v[2] >= 0)) |
                                    ((d2 < 0) & (v[3] <= 0) & (v[4] <= 0) & (-v[2] <= 0));
                // The corner weights and the depth in whichever triangle holds the sample:
                // for a b c, the edge values of b-c, c-a and a-b over their sum; for a c d,
                // those of c-d, d-a and a-c (the diagonal, reversed).
                const float a0 = v[1] / d1, a1 = v[2] / d1, a2 = v[0] / d1;
                const float c0 = v[3] / d2, c2 = v[4] / d2, c3 = -v[2] / d2;
                const float z1 = a0 * az[0] + a1 * az[1] + a2 * az[2] + 0.0f * az[3];
                const float z2 = c0 * az[0] + 0.0f * az[1] + c2 * az[2] + c3 * az[3];
                const float z = select(abc, z1, z2);
                r.w[0][c] = select(abc, a0, c0);
                r.w[1][c] = select(abc, a1, 0.0f);
                r.w[2][c] = select(abc, a2, c2);
                r.w[3][c] = select(abc, 0.0f, c3);
                r.z[c] = z;
                r.in[c] = (abc | acd) & int32_t(c < count) & int32_t(z >= nearZ) & int32_t(z <= farZ) &
                          int32_t(z < limit[c]);
            }
            int32_t any = 0;
            for (int c = 0; c < Row::kWidth; ++c) any |= r.in[c];
            return any != 0;
        }
    };

    // --- pieces -------------------------------------------------------------------------

    // The piece's camera-space bound, computed once per piece.
    const Bound3& cameraBound(PieceTask& t) const {
        if (!t.hasBound) {
            t.bound = computeBound(t);
            t.hasBound = true;
        }
        return t.bound;
    }
    Bound3 computeBound(const PieceTask& t) const {
        Bound3 ob = t.piece.bound();
        Bound3 cb;
        for (const Matrix4& m : t.prim->dice.objectToCamera) cb.extend(ob.transformed(m));
        if (t.prim->attributes->displacementBound > 0) cb.pad(t.prim->attributes->displacementBound);
        return cb;
    }

    // Raster rectangle of a camera-space bound (points in front of the eye only).
    void rasterRect(const Bound3& cb, float& x0, float& x1, float& y0, float& y1) const {
        x0 = y0 = kInf;
        x1 = y1 = -kInf;
        for (int c = 0; c < 8; ++c) {
            Vec3 p = cb.corner(c);
            if (cam.perspective) p.z = std::max(p.z, nearZ);
            Vec3 r = cam.toRaster(p);
            x0 = std::min(x0, r.x), x1 = std::max(x1, r.x), y0 = std::min(y0, r.y), y1 = std::max(y1, r.y);
        }
        if (cam.depthOfField()) {
            float c = std::max(std::fabs(cam.circleOfConfusion(std::max(cb.min.z, nearZ))),
                               std::fabs(cam.circleOfConfusion(std::max(cb.max.z, nearZ))));
            x0 -= c, x1 += c, y0 -= c, y1 += c;
        }
    }

    void warnEyeSplit(const PieceTask& t) {
        std::lock_guard<std::mutex> lock(warnMutex);
        if (std::find(eyeWarned.begin(), eyeWarned.end(), t.prim->id) != eyeWarned.end()) return;
        eyeWarned.push_back(t.prim->id);
        const auto& a = *t.prim->attributes;
        std::string who = std::string(t.piece.surface->kind()) + (a.name.empty() ? "" : " \"" + a.name + "\"");
        diags.warning(a.loc, who + " crosses the eye plane and cannot be split away from it after " +
                                 std::to_string(opt.eyeSplits) +
                                 " eye-splits (Option \"limits\" \"eyesplits\"); its micropolygons at the eye are dropped");
    }

    void processPiece(PieceTask t, int bx, int by, Buffer& buf, std::vector<PieceTask>& queue) {
        stats.pieces.fetch_add(1, std::memory_order_relaxed);
        PhaseTimer splitTiming(stats.phaseNanos[RenderStats::Split]);
        const ObjectAttributes& attr = *t.prim->attributes;
        Bound3 cb = cameraBound(t);
        if (cb.empty() || cb.max.z < nearZ || cb.min.z > farZ) {
            stats.culledOffscreen.fetch_add(1, std::memory_order_relaxed);
            return;
        }
        bool crossesEye = cam.perspective && cb.min.z < eyeZ;
        // Procedurals and element groups across the eye plane open at once: their parts
        // may well be clear of it.
        if (crossesEye && expandPiece(t, queue)) return;
        if (crossesEye && t.piece.eyeSplits < opt.eyeSplits) {
            stats.eyeSplits.fetch_add(1, std::memory_order_relaxed);
            SurfacePiece a, b2;
            float lu = 1, lv = 1;
            rasterExtent(t.piece, t.prim->dice.objectToCamera[0], cam.cameraToRaster(), nearZ, lu, lv);
            t.piece.split(lu >= lv ? 0 : 1, a, b2);
            a.eyeSplits = b2.eyeSplits = t.piece.eyeSplits + 1;
            PieceTask ta = t, tb = t;
            ta.piece = a, tb.piece = b2;
            ta.path = t.path * 2, tb.path = t.path * 2 + 1;
            ta.hasBound = tb.hasBound = false;
            queue.push_back(std::move(ta));
            queue.push_back(std::move(tb));
            return;
        }
        if (crossesEye) warnEyeSplit(t);
        float x0, x1, y0, y1;
        rasterRect(cb, x0, x1, y0, y1);
        int rbx0, rbx1, rby0, rby1;
        if (!bucketRange(x0, x1, y0, y1, rbx0, rbx1, rby0, rby1)) {
            stats.culledOffscreen.fetch_add(1, std::memory_order_relaxed);
            return;
        }
        rbx0 = std::max(rbx0, t.rx0), rbx1 = std::min(rbx1, t.rx1);
        rby0 = std::max(rby0, t.ry0), rby1 = std::min(rby1, t.ry1);
        if (rbx0 > rbx1 || rby0 > rby1) {
            stats.culledOffscreen.fetch_add(1, std::memory_order_relaxed);
            return;
        }
        t.rx0 = rbx0, t.rx1 = rbx1, t.ry0 = rby0, t.ry1 = rby1;
        t.zmin = cb.min.z;
        if (rbx0 != bx || rby0 != by) {
            // It starts in a later bucket.
            push(rbx0, rby0, std::move(t));
            return;
        }
        // Hidden here behind opaque samples: pass it on to the rest of its region.
        if (attr.cullHidden && !midpoint && cb.min.z > occluderDepth(buf, x0, x1, y0, y1)) {
            forwardHidden(std::move(t), bx, by);
            return;
        }
        // A group of points each smaller than a micropolygon is diced as one grid.
        if (smallElements(t)) {
            splitTiming.stop();
            diceShadeSample(t, 0, 0, bx, by, buf);
            return;
        }
        // A procedural or a group of curves or points opens only here, in the first
        // bucket that needs it and sees it.
        if (expandPiece(t, queue)) return;
        // Diceable? Micropolygons of ShadingRate pixels, grids of at most gridsize of them.
        // The size counts the part nearer than the near clipping plane too: depth is
        // interpolated linearly across a micropolygon, so one reaching far past the plane
        // would be cut in the wrong place; pieces wholly nearer than it are culled above.
        float lu = 0, lv = 0;
        rasterExtent(t.piece, t.prim->dice.objectToCamera[0], cam.cameraToRaster(), eyeZ, lu, lv);
        float side = std::sqrt(std::max(attr.shadingRate, 1e-4f));
        int mu = std::max(1, int(std::ceil(lu / side))), mv = std::max(1, int(std::ceil(lv / side)));
        bool onLattice = false;
        if (int rate = t.piece.surface->diceRate(); rate > 0) {
            // A mesh face diced on its own lattice (crack-free meshes, libgeom/surface.h).
            onLattice = true;
            mu = std::max(1, int(std::lround(float(rate) * (t.piece.u1 - t.piece.u0))));
            mv = std::max(1, int(std::lround(float(rate) * (t.piece.v1 - t.piece.v0))));
        } else if (attr.binaryDicing) {
            auto pow2 = [](int x) {
                int p = 1;
                while (p < x) p <<= 1;
                return p;
            };
            mu = pow2(mu), mv = pow2(mv);
        }
        if (size_t(mu) * size_t(mv) > size_t(std::max(opt.gridSize, 1)) && (t.piece.u1 - t.piece.u0) > 1e-6f) {
            stats.splits.fetch_add(1, std::memory_order_relaxed);
            SurfacePiece a, b2;
            t.piece.split(onLattice ? (mu >= mv ? 0 : 1) : splitDirection(t, mu, mv), a, b2);
            PieceTask ta = t, tb = t;
            ta.piece = a, tb.piece = b2;
            ta.path = t.path * 2, tb.path = t.path * 2 + 1;
            ta.hasBound = tb.hasBound = false;
            queue.push_back(std::move(ta));
            queue.push_back(std::move(tb));
            return;
        }
        splitTiming.stop();
        diceShadeSample(t, mu + 1, mv + 1, bx, by, buf);
    }

    // Replaces a procedural by the pieces of the primitives it makes, and a surface made
    // of elements by its parts (libgeom/elements.h); false for anything else. The parts
    // keep the piece's bucket region.
    bool expandPiece(PieceTask& t, std::vector<PieceTask>& queue) {
        uint64_t salt = 0;
        auto add = [&](std::shared_ptr<const Surface> s, const ScenePrimitive* prim,
                       std::shared_ptr<const ScenePrimitive> owner) {
            PieceTask c;
            c.piece.surface = std::move(s);
            c.prim = prim;
            c.owner = std::move(owner);
            c.path = vm::hash64(t.path * 0x100000001b3ull + ++salt) | 1;
            c.rx0 = t.rx0, c.rx1 = t.rx1, c.ry0 = t.ry0, c.ry1 = t.ry1;
            queue.push_back(std::move(c));
        };
        if (t.prim->deferred) {
            // The level of detail is the raster area of the bound.
            float x0, x1, y0, y1;
            rasterRect(cameraBound(t), x0, x1, y0, y1);
            float detail = std::isfinite((x1 - x0) * (y1 - y0)) ? (x1 - x0) * (y1 - y0) : 1e38f;
            std::vector<std::shared_ptr<const ScenePrimitive>> made;
            t.prim->deferred->expand(detail, t.prim->id, made);
            stats.proceduralsExpanded.fetch_add(1, std::memory_order_relaxed);
            for (const auto& p : made)
                for (const auto& s : p->surfaces) add(s, p.get(), p);
            return true;
        }
        std::vector<std::shared_ptr<const Surface>> parts;
        if (!t.piece.surface->expand(parts)) return false;
        for (auto& s : parts) add(std::move(s), t.prim, t.owner);
        return true;
    }

    // True for an element group of few enough elements, each at most two micropolygons
    // across at the nearest depth of the piece's bound: one micropolygon of the disc's
    // area each is as close as a 2 x 2 dicing would be, at a fraction of the cost.
    bool smallElements(PieceTask& t) {
        const auto* group = dynamic_cast<const ElementGroup*>(t.piece.surface.get());
        if (!group || group->count() > ElementGroup::kBatchElements || !(group->elementSize() > 0)) return false;
        const Matrix4& M = t.prim->dice.objectToCamera[0];
        float z = cam.perspective ? std::max(cameraBound(t).min.z, nearZ) : 1.0f;
        float pixelsPerUnit = std::fabs(cam.toRaster(Vec3(1, 0, z)).x - cam.toRaster(Vec3(0, 0, z)).x) *
                              std::cbrt(std::fabs(M.determinant()));
        return group->elementSize() * pixelsPerUnit <= 2 * std::sqrt(std::max(t.prim->attributes->shadingRate, 1e-4f));
    }

    // Which way to split a piece that is too big to dice: across the line where it turns
    // from facing the camera to facing away, when it has one (so the back half can be
    // culled behind the front half before it is diced), else across its longer side. A
    // side that alone holds more than a grid is always split first: splitting the other
    // way forever would never make the piece diceable.
    int splitDirection(const PieceTask& t, int mu, int mv) const {
        int gridSize = std::max(opt.gridSize, 1);
        if (mu > gridSize || mv > gridSize) return mu >= mv ? 0 : 1;
        const int n = 5;
        int8_t facing[n][n];
        const Matrix4& M = t.prim->dice.objectToCamera[0];
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                float u = t.piece.u0 + (t.piece.u1 - t.piece.u0) * float(i) / float(n - 1);
                float v = t.piece.v0 + (t.piece.v1 - t.piece.v0) * float(j) / float(n - 1);
                Vec3 P, du, dv;
                t.piece.surface->evaluate(0, u, v, P, du, dv);
                Vec3 N = cross(M.transformVector(du), M.transformVector(dv));
                Vec3 view = cam.perspective ? M.transformPoint(P) : Vec3(0, 0, 1);
                float d = dot(N, view);
                facing[j][i] = d > 0 ? 1 : (d < 0 ? -1 : 0);
            }
        int changesU = 0, changesV = 0;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i + 1 < n; ++i) {
                changesU += facing[j][i] * facing[j][i + 1] < 0;
                changesV += facing[i][j] * facing[i + 1][j] < 0;
            }
        if (changesU != changesV) return changesV > changesU ? 1 : 0;
        return mu >= mv ? 0 : 1;
    }

    void forwardHidden(PieceTask t, int bx, int by) {
        stats.culledHidden.fetch_add(1, std::memory_order_relaxed);
        if (!t.share && (t.rx1 > bx || t.ry1 > by)) {
            t.share = std::make_shared<ForwardShare>();
            t.share->liveGridBytes = &liveGridBytes;
        }
        if (t.rx1 > bx) {   // the rest of this row
            PieceTask r = t;
            r.rx0 = bx + 1, r.ry0 = by, r.ry1 = by;
            push(bx + 1, by, std::move(r));
        }
        if (t.ry1 > by) {   // the rows below
            PieceTask d = t;
            d.ry0 = by + 1;
            push(t.rx0, by + 1, std::move(d));
        }
    }

    // The blocks of a grid whose raster positions (and circles of confusion) are set.
    static void makeBlocks(SampledGrid& g) {
        const int nu = g.nu, nv = g.nv, K = SampledGrid::kBlock;
        float maxCoc = 0;
        for (float c : g.coc) maxCoc = std::max(maxCoc, std::fabs(c));
        g.blocks.clear();
        for (int j0 = 0; j0 + 1 < nv; j0 += K)
            for (int i0 = 0; i0 + 1 < nu; i0 += K) {
                SampledGrid::Block b{i0, std::min(i0 + K, nu - 1), j0, std::min(j0 + K, nv - 1), kInf, -kInf, kInf, -kInf, kInf};
                for (size_t t = 0; t < g.x.size(); ++t)
                    for (int j = b.j0; j <= b.j1; ++j)
                        for (int i = b.i0; i <= b.i1; ++i) {
                            size_t v = size_t(j * nu + i);
                            b.xmin = std::min(b.xmin, g.x[t][v]), b.xmax = std::max(b.xmax, g.x[t][v]);
                            b.ymin = std::min(b.ymin, g.y[t][v]), b.ymax = std::max(b.ymax, g.y[t][v]);
                            b.zmin = std::min(b.zmin, g.z[t][v]);
                        }
                b.xmin -= maxCoc, b.xmax += maxCoc, b.ymin -= maxCoc, b.ymax += maxCoc;
                g.blocks.push_back(b);
            }
    }

    void diceShadeSample(const PieceTask& t, int nu, int nv, int bx, int by, Buffer& buf) {
        if (t.share) {
            std::shared_ptr<const SampledGrid> made;
            {
                std::lock_guard<std::mutex> lock(t.share->mutex);
                auto it = t.share->grids.find(t.path);
                if (it != t.share->grids.end()) made = it->second;
            }
            if (made) {
                deliver(made, t, bx, by, buf);
                return;
            }
        }
        const ObjectAttributes& attr = *t.prim->attributes;
        ShadingGrid g;
        DiceSetup setup = t.prim->dice;
        auto addVars = [&](const std::shared_ptr<ShaderInstance>& s) {
            if (!s) return;
            for (int idx : s->shader().object().parameters())
                setup.primvars.push_back(Symbol(s->shader().object().symbols[size_t(idx)].name));
        };
        addVars(attr.surface);
        addVars(attr.displacement);
        addVars(attr.atmosphere);
        {
            auto timing = timer(RenderStats::Dice);
            if (nu == 0) {   // a batch of small elements (smallElements)
                if (!static_cast<const ElementGroup&>(*t.piece.surface).diceBatch(setup, g)) return;
                nu = g.nu, nv = g.nv;
            } else {
                dicePiece(t.piece, nu, nv, setup, g);
            }
        }
        int n = g.count();
        stats.grids.fetch_add(1, std::memory_order_relaxed);
        stats.micropolygons.fetch_add(g.elementPairs ? uint64_t(nv / 2) : uint64_t(nu - 1) * uint64_t(nv - 1),
                                      std::memory_order_relaxed);

        ShadingContext& ctx = shadingContext();
        std::vector<float> Ci(size_t(3 * n), 0.0f), Oi(size_t(3 * n), 1.0f), I(size_t(3 * n));
        for (int k = 0; k < 3 * n; ++k) I[size_t(k)] = cam.perspective ? g.P[size_t(k)] : (k >= 2 * n ? 1.0f : 0.0f);
        float E[3] = {0, 0, 0}, time[1] = {cam.shutter[0]}, dtime[1] = {cam.shutter[1] - cam.shutter[0]};
        float du[1] = {g.du}, dv[1] = {g.dv}, ncomps[1] = {3};
        RegularGridTopology topo(nu, nv, g.du, g.dv);
        ShadingPoints pts;
        pts.count = n;
        pts.topology = &topo;
        auto bind = [&](Global gl, float* d, bool varying) { pts.global(gl) = {d, varying}; };
        bind(Global::P, g.P.data(), true);
        bind(Global::N, g.N.data(), true);
        bind(Global::Ng, g.Ng.data(), true);
        bind(Global::dPdu, g.dPdu.data(), true);
        bind(Global::dPdv, g.dPdv.data(), true);
        bind(Global::I, I.data(), true);
        bind(Global::E, E, false);
        bind(Global::Cs, g.Cs.data(), true);
        bind(Global::Os, g.Os.data(), true);
        bind(Global::Ci, Ci.data(), true);
        bind(Global::Oi, Oi.data(), true);
        bind(Global::s, g.s.data(), true);
        bind(Global::t, g.t.data(), true);
        bind(Global::u, g.u.data(), true);
        bind(Global::v, g.v.data(), true);
        bind(Global::du, du, false);
        bind(Global::dv, dv, false);
        bind(Global::time, time, false);
        bind(Global::dtime, dtime, false);
        bind(Global::ncomps, ncomps, false);
        for (const auto& pv : g.primvars)
            pts.primvars.push_back({pv.name, pv.type, pv.varying, pv.floats.data(), pv.strings.data()});
        pts.objectToCurrent = t.prim->dice.objectToCamera[0];
        pts.flipNormals = g.flipped;
        for (const ShaderInstance* l : attr.lights) pts.lights.push_back({l});
        pts.seed = vm::hash64(uint64_t(t.prim->id) * 0x100000001b3ull ^ t.path);
        pts.renderState = attr.renderState;
        ctx.beginBatch(pts);

        // Displacement, then the bound check. The displacement of the first motion time
        // moves the later ones alike.
        std::vector<float> offset;
        if (attr.displacement) {
            std::vector<float> P0 = g.P;
            auto timing = timer(RenderStats::Displace);
            ctx.run(*attr.displacement);
            float worst = 0;
            for (int k = 0; k < n; ++k) {
                Vec3 d(g.P[size_t(k)] - P0[size_t(k)], g.P[size_t(n + k)] - P0[size_t(n + k)],
                       g.P[size_t(2 * n + k)] - P0[size_t(2 * n + k)]);
                float l = length(d);
                if (l > attr.displacementBound) {
                    worst = std::max(worst, l);
                    // Clip to the bound: geometry outside it could fall in buckets
                    // that are already finished.
                    Vec3 c = d * (attr.displacementBound / l);
                    g.P[size_t(k)] = P0[size_t(k)] + c.x;
                    g.P[size_t(n + k)] = P0[size_t(n + k)] + c.y;
                    g.P[size_t(2 * n + k)] = P0[size_t(2 * n + k)] + c.z;
                }
            }
            if (worst > attr.displacementBound * 1.0001f + 1e-6f) {
                std::string who = std::string(t.piece.surface->kind()) + (attr.name.empty() ? "" : " \"" + attr.name + "\"");
                char msg[256];
                std::snprintf(msg, sizeof(msg), "displaced by %.4g, beyond its displacementbound %.4g (by %.4g); "
                                                "the displacement was clipped to the bound",
                              double(worst), double(attr.displacementBound), double(worst - attr.displacementBound));
                diags.warning(attr.loc, who + " " + msg);
            }
            // Ng of the displaced surface.
            std::vector<float> dx(static_cast<size_t>(3 * n)), dy(size_t(3 * n));
            for (int c = 0; c < 3; ++c)
                topo.derivatives(g.P.data() + c * n, dx.data() + c * n, dy.data() + c * n);
            float sign = g.flipped ? -1.0f : 1.0f;
            for (int k = 0; k < n; ++k) {
                Vec3 a(dx[size_t(k)], dx[size_t(n + k)], dx[size_t(2 * n + k)]);
                Vec3 b(dy[size_t(k)], dy[size_t(n + k)], dy[size_t(2 * n + k)]);
                Vec3 ng = normalize(cross(a, b)) * sign;
                if (ng == Vec3()) continue;
                g.Ng[size_t(k)] = ng.x, g.Ng[size_t(n + k)] = ng.y, g.Ng[size_t(2 * n + k)] = ng.z;
            }
            for (int k = 0; k < 3 * n; ++k)
                I[size_t(k)] = cam.perspective ? g.P[size_t(k)] : (k >= 2 * n ? 1.0f : 0.0f);
            if (!g.Pmotion.empty()) {
                offset.resize(size_t(3 * n));
                for (int k = 0; k < 3 * n; ++k) offset[size_t(k)] = g.P[size_t(k)] - P0[size_t(k)];
            }
        }

        // Raster positions and the grid-level culling tests before the surface shader.
        auto sg = std::make_shared<SampledGrid>();
        sg->nu = nu, sg->nv = nv;
        sg->id = uint32_t(t.prim->id);
        sg->path = t.path;
        sg->smooth = attr.smoothShading;
        sg->matte = attr.matte;
        if (t.piece.surface->trimmed()) {
            sg->trim = t.piece.surface;
            sg->u = g.u, sg->v = g.v;
        }
        size_t keys = std::max<size_t>(1, g.Pmotion.size() + 1);
        sg->x.resize(keys), sg->y.resize(keys), sg->z.resize(keys);
        sg->times = g.motionTimes.empty() ? std::vector<float>{cam.shutter[0]} : g.motionTimes;
        float rx0 = kInf, rx1 = -kInf, ry0 = kInf, ry1 = -kInf, zmin = kInf;
        for (size_t key = 0; key < keys; ++key) {
            const std::vector<float>& P = key == 0 ? g.P : g.Pmotion[key - 1];
            // Displacement moves every motion key alike.
            sg->x[key].resize(size_t(n)), sg->y[key].resize(size_t(n)), sg->z[key].resize(size_t(n));
            for (int k = 0; k < n; ++k) {
                Vec3 p(P[size_t(k)], P[size_t(n + k)], P[size_t(2 * n + k)]);
                if (key > 0 && !offset.empty())
                    p += Vec3(offset[size_t(k)], offset[size_t(n + k)], offset[size_t(2 * n + k)]);
                Vec3 r = cam.toRaster(p);
                sg->x[key][size_t(k)] = r.x, sg->y[key][size_t(k)] = r.y, sg->z[key][size_t(k)] = p.z;
                rx0 = std::min(rx0, r.x), rx1 = std::max(rx1, r.x), ry0 = std::min(ry0, r.y), ry1 = std::max(ry1, r.y);
                zmin = std::min(zmin, p.z);
            }
        }
        // Faces diced on a lattice (Surface::diceRate) share their edge vertices exactly.
        if (t.piece.surface->diceRate() <= 0) closeCracks(t.piece, *sg);
        if (cam.depthOfField()) {
            sg->coc.resize(size_t(n));
            float mc = 0;
            for (int k = 0; k < n; ++k) {
                sg->coc[size_t(k)] = cam.circleOfConfusion(g.P[size_t(2 * n + k)]);
                mc = std::max(mc, std::fabs(sg->coc[size_t(k)]));
            }
            rx0 -= mc, rx1 += mc, ry0 -= mc, ry1 += mc;
        }
        // Visibility per micropolygon: in front of the eye, and facing the camera for
        // one-sided surfaces.
        int mps = (nu - 1) * (nv - 1), visibleCount = 0;
        sg->visible.assign(size_t(mps), 1);
        for (int j = 0; j + 1 < nv; ++j)
            for (int i = 0; i + 1 < nu; ++i) {
                int mp = j * (nu - 1) + i;
                int vi[4] = {j * nu + i, j * nu + i + 1, (j + 1) * nu + i + 1, (j + 1) * nu + i};
                bool vis = !(g.elementPairs && (j & 1));
                Vec3 ng, p;
                for (int k = 0; k < 4; ++k) {
                    size_t v = size_t(vi[k]);
                    if (g.P[size_t(2 * n) + v] < eyeZ) vis = false;
                    ng += Vec3(g.Ng[v], g.Ng[size_t(n) + v], g.Ng[size_t(2 * n) + v]);
                    p += Vec3(g.P[v], g.P[size_t(n) + v], g.P[size_t(2 * n) + v]);
                }
                if (vis && attr.sides == 1) {
                    Vec3 view = cam.perspective ? p : Vec3(0, 0, 1);
                    if (dot(ng, view) > 0) vis = false;
                }
                sg->visible[size_t(mp)] = vis;
                visibleCount += vis;
            }
        makeBlocks(*sg);
        sg->cullHidden = attr.cullHidden && !midpoint;
        if (visibleCount == 0) {
            stats.culledBackfacing.fetch_add(1, std::memory_order_relaxed);
            ctx.endBatch();
            return;
        }
        int fbx0, fbx1, fby0, fby1;
        if (!bucketRange(rx0, rx1, ry0, ry1, fbx0, fbx1, fby0, fby1)) {
            ctx.endBatch();
            return;
        }
        int gbx0 = std::max(fbx0, t.rx0), gbx1 = std::min(fbx1, t.rx1);
        int gby0 = std::max(fby0, t.ry0), gby1 = std::min(fby1, t.ry1);
        // Hidden in this bucket, and the only one it reaches: not shaded at all. The test
        // is per block, so a grid whose bound pokes out past the opaque samples in front
        // (the back half of a small sphere) is still caught.
        if (sg->cullHidden && gbx0 == bx && gbx1 == bx && gby0 == by && gby1 == by &&
            (zmin > occluderDepth(buf, rx0, rx1, ry0, ry1) ||
             std::all_of(sg->blocks.begin(), sg->blocks.end(), [&](const SampledGrid::Block& k) {
                 return k.zmin > occluderDepth(buf, k.xmin, k.xmax, k.ymin, k.ymax);
             }))) {
            stats.culledHidden.fetch_add(1, std::memory_order_relaxed);
            ctx.endBatch();
            return;
        }

        // Surface and atmosphere.
        PhaseTimer shadeTiming(stats.phaseNanos[RenderStats::Shade]);
        if (attr.surface) {
            ctx.run(*attr.surface);
        } else {
            // No Surface: PRMan's defaultsurface, Ci = Cs * (0.2 + 0.8 * |N.I|) with unit N, I.
            for (int k = 0; k < n; ++k) {
                Vec3 N = normalize(Vec3(g.N[size_t(k)], g.N[size_t(n + k)], g.N[size_t(2 * n + k)]));
                Vec3 In = normalize(Vec3(I[size_t(k)], I[size_t(n + k)], I[size_t(2 * n + k)]));
                float f = 0.2f + 0.8f * std::fabs(dot(N, In));
                for (int c = 0; c < 3; ++c) {
                    Oi[size_t(c * n + k)] = g.Os[size_t(c * n + k)];
                    Ci[size_t(c * n + k)] = g.Cs[size_t(c * n + k)] * g.Os[size_t(c * n + k)] * f;
                }
            }
        }
        if (attr.atmosphere) ctx.run(*attr.atmosphere);
        shadeTiming.stop();
        stats.shadedPoints.fetch_add(uint64_t(n), std::memory_order_relaxed);

        sg->C = std::move(Ci);
        sg->O = std::move(Oi);
        if (aovFloats) {
            sg->aov.assign(size_t(aovFloats) * size_t(n), 0.0f);
            for (const auto& ch : aovs) fetchOutput(ctx, attr, g, *sg, ch, n);
        }
        ctx.endBatch();
        sg->bx0 = fbx0, sg->bx1 = fbx1, sg->by0 = fby0, sg->by1 = fby1;
        // Other parts of a passed-on piece sample this grid rather than dice it again.
        const bool kept = t.share && (fbx0 < t.rx0 || fbx1 > t.rx1 || fby0 < t.ry0 || fby1 > t.ry1);
        if (kept || gbx1 > gbx0 || gby1 > gby0 || gbx0 != bx || gby0 != by) {
            sg->counted = true;
            size_t live = liveGridBytes.fetch_add(sg->bytes()) + sg->bytes();
            uint64_t peak = stats.peakGridBytes.load();
            while (live > peak && !stats.peakGridBytes.compare_exchange_weak(peak, live)) {
            }
        }
        if (kept) {
            std::lock_guard<std::mutex> lock(t.share->mutex);
            t.share->grids.emplace(t.path, sg);
        }
        deliver(sg, t, bx, by, buf);
    }

    // Samples grid `sg` into this bucket and hands it to the other buckets of task t's
    // region that its bound reaches.
    void deliver(const std::shared_ptr<const SampledGrid>& sg, const PieceTask& t, int bx, int by, Buffer& buf) {
        int gbx0 = std::max(sg->bx0, t.rx0), gbx1 = std::min(sg->bx1, t.rx1);
        int gby0 = std::max(sg->by0, t.ry0), gby1 = std::min(sg->by1, t.ry1);
        if (gbx0 > gbx1 || gby0 > gby1) return;
        bool here = gbx0 <= bx && bx <= gbx1 && gby0 <= by && by <= gby1;
        if (here) {
            auto timing = timer(RenderStats::Sample);
            sampleGrid(buf, *sg);
        }
        if (gbx1 > gbx0 || gby1 > gby0 || !here) {
            for (int y = gby0; y <= gby1; ++y)
                for (int x = gbx0; x <= gbx1; ++x) {
                    if (x == bx && y == by) continue;
                    BucketState& b = *buckets[size_t(y * nbx + x)];
                    std::lock_guard<std::mutex> lock(b.mutex);
                    b.grids.push_back(sg);
                }
        }
    }

    // Neighbouring grids of one surface meet at T-junctions when they are diced at
    // different rates: the finer side's edge vertices lie on the curved surface, the
    // coarser side's edge is a chord, and a sliver between them can let a sample through.
    // The grid edges inside the primitive (inside the surface, or on a seam between two
    // patches of a PatchMesh) are pushed outwards in raster space by a bound of that
    // sliver: half the largest second difference along the edge (the bulge of a chord
    // twice as long), plus a thousandth of a pixel.
    static void closeCracks(const SurfacePiece& piece, SampledGrid& g) {
        int nu = g.nu, nv = g.nv;
        const Surface& s = *piece.surface;
        bool edge[4] = {piece.v0 > 0 || s.vRange[0] > 0, piece.u1 < 1 || s.uRange[1] < 1,   // v0, u1
                        piece.v1 < 1 || s.vRange[1] < 1, piece.u0 > 0 || s.uRange[0] > 0};  // v1, u0
        for (int e = 0; e < 4; ++e) {
            if (!edge[e]) continue;
            bool alongU = e == 0 || e == 2;
            int count = alongU ? nu : nv;
            auto vertex = [&](int k, int depth) {
                if (e == 0) return depth * nu + k;
                if (e == 2) return (nv - 1 - depth) * nu + k;
                if (e == 1) return k * nu + (nu - 1 - depth);
                return k * nu + depth;
            };
            for (size_t key = 0; key < g.x.size(); ++key) {
                std::vector<float>& X = g.x[key];
                std::vector<float>& Y = g.y[key];
                float bulge = 0;
                for (int k = 1; k + 1 < count; ++k) {
                    size_t a = size_t(vertex(k - 1, 0)), b = size_t(vertex(k, 0)), c = size_t(vertex(k + 1, 0));
                    float dx = X[a] - 2 * X[b] + X[c], dy = Y[a] - 2 * Y[b] + Y[c];
                    bulge = std::max(bulge, std::sqrt(dx * dx + dy * dy));
                }
                float delta = std::min(0.5f * bulge + 0.001f, 0.25f);
                int inner = (alongU ? nv : nu) > 1 ? 1 : 0;
                for (int k = 0; k < count; ++k) {
                    size_t b = size_t(vertex(k, 0)), in = size_t(vertex(k, inner));
                    float ox = X[b] - X[in], oy = Y[b] - Y[in];
                    float l = std::sqrt(ox * ox + oy * oy);
                    if (l <= 0) continue;
                    X[b] += delta * ox / l;
                    Y[b] += delta * oy / l;
                }
            }
        }
    }

    // Copies an output variable of the shaders (surface first, then displacement, then
    // atmosphere) or a global into the grid's AOV storage.
    void fetchOutput(ShadingContext& ctx, const ObjectAttributes& attr, const ShadingGrid& g, SampledGrid& sg,
                     const FrameBuffer::Channel& ch, int n) {
        float* dst = sg.aov.data() + size_t(ch.offset) * size_t(n);
        for (const auto* inst : {attr.surface.get(), attr.displacement.get(), attr.atmosphere.get()}) {
            if (!inst) continue;
            bool varying = false;
            TypeSpec type;
            const float* f = ctx.output(*inst, ch.name, &varying, &type);
            if (!f) continue;
            int comps = std::min(ch.components, std::max(floatsPerValue(type.type), 1));
            for (int c = 0; c < comps; ++c)
                for (int k = 0; k < n; ++k) dst[size_t(c) * size_t(n) + size_t(k)] = varying ? f[c * n + k] : f[c];
            return;
        }
        const std::vector<float>* src = nullptr;
        if (ch.name == "N") src = &g.N;
        else if (ch.name == "Ng") src = &g.Ng;
        else if (ch.name == "P") src = &g.P;
        else if (ch.name == "s") src = &g.s;
        else if (ch.name == "t") src = &g.t;
        else if (ch.name == "u") src = &g.u;
        else if (ch.name == "v") src = &g.v;
        else if (ch.name == "Cs") src = &g.Cs;
        else if (ch.name == "Os") src = &g.Os;
        if (src) std::memcpy(dst, src->data(), sizeof(float) * std::min(src->size(), size_t(ch.components) * size_t(n)));
    }

    // --- resolve -------------------------------------------------------------------------

    // Neighbouring grids of one surface overlap along their shared edge (closeCracks
    // pushes grid edges outwards so that opaque surfaces have no cracks), and
    // micropolygons of one grid share their edges, so a sample there can take the same
    // surface point twice; an opaque surface does not mind (the nearest point wins), a
    // transparent one would be counted twice. Of the points of one primitive with the
    // same winding on the screen, a point whose depth is within the two micropolygons'
    // depth ranges of a point kept before it is that point again, and is dropped: a
    // surface folded over itself shows its other side with the other winding, and a
    // layer of it farther than a micropolygon's depth range is another layer. `points`
    // is sorted by depth; `widest` is the largest reach among them.
    static void dropSeamDuplicates(std::vector<const TransNode*>& points, float widest) {
        size_t kept = 0;
        for (size_t k = 0; k < points.size(); ++k) {
            const TransNode* p = points[k];
            float slack = 1e-5f * std::fabs(p->z);
            bool again = false;
            for (size_t q = kept; q-- > 0;) {
                const TransNode* o = points[q];
                float gap = p->z - o->z;
                if (gap > 2 * widest + slack) break;
                if (o->id == p->id && o->front == p->front && gap <= o->reach + p->reach + slack) {
                    again = true;
                    break;
                }
            }
            if (!again) points[kept++] = p;
        }
        points.resize(kept);
    }

    // Composites sample k's visible points front to back.
    void resolveSample(const Buffer& b, size_t k, float* C, float& alpha, float* A,
                       std::vector<const TransNode*>& tmp) const {
        const float opaqueZ = b.depth[k];
        const bool shown = opaqueZ < kInf && !b.hit[k].matte;
        if (b.trans[k] < 0) {
            // Only an opaque point (or nothing).
            for (int c = 0; c < 3; ++c) C[c] = shown ? b.hit[k].C[c] : 0.0f;
            alpha = shown ? 1.0f : 0.0f;
            for (int a = 0; a < aovFloats; ++a) A[a] = shown ? b.aovPool[size_t(b.hit[k].aov + a)] : 0.0f;
            return;
        }
        tmp.clear();
        float widest = 0;
        for (int i = b.trans[k]; i >= 0; i = b.nodes[size_t(i)].next)
            if (b.nodes[size_t(i)].z < opaqueZ) {
                tmp.push_back(&b.nodes[size_t(i)]);
                widest = std::max(widest, b.nodes[size_t(i)].reach);
            }
        std::sort(tmp.begin(), tmp.end(), [](const TransNode* a, const TransNode* c) {
            return a->z != c->z ? a->z < c->z : a->id < c->id;
        });
        dropSeamDuplicates(tmp, widest);
        float T[3] = {1, 1, 1};
        C[0] = C[1] = C[2] = 0;
        alpha = 0;
        for (int a = 0; a < aovFloats; ++a) A[a] = 0;
        for (const TransNode* nd : tmp) {
            float w = (T[0] + T[1] + T[2]) / 3;
            if (!nd->matte) {
                for (int c = 0; c < 3; ++c) C[c] += T[c] * nd->C[c];
                alpha += w * (nd->O[0] + nd->O[1] + nd->O[2]) / 3;
                for (int a = 0; a < aovFloats; ++a) A[a] += w * b.aovPool[size_t(nd->aov + a)];
            }
            for (int c = 0; c < 3; ++c) T[c] *= 1 - nd->O[c];
            if (1 - T[0] >= opt.opacityThreshold[0] && 1 - T[1] >= opt.opacityThreshold[1] &&
                1 - T[2] >= opt.opacityThreshold[2])
                return;
        }
        if (shown) {
            float w = (T[0] + T[1] + T[2]) / 3;
            for (int c = 0; c < 3; ++c) C[c] += T[c] * b.hit[k].C[c];
            alpha += w;
            for (int a = 0; a < aovFloats; ++a) A[a] += w * b.aovPool[size_t(b.hit[k].aov + a)];
        }
    }

    // The filter sums a cell's samples kLanes at a time, in vectors of four.
    static constexpr int kLanes = 16;
    static Lane4 load4(const float* p) {
        Lane4 v;
        std::memcpy(&v, p, sizeof v);
        return v;
    }
    // The weights of kLanes samples (products of a and c, else a itself), added to *wsum,
    // and their weighted values (rows of `stride` floats at v) to sum[0..per).
    static void weighLanes(const float* a, const float* c, const float* v, size_t stride, int per, Lane4* wsum,
                           Lane4* sum) {
        for (int s = 0; s < kLanes; s += 4) {
            const Lane4 w = c ? load4(a + s) * load4(c + s) : load4(a + s);
            *wsum += w;
            if (v)
                for (int k = 0; k < per; ++k) sum[k] += w * load4(v + size_t(k) * stride + size_t(s));
        }
    }
    static float total(Lane4 v) { return (v[0] + v[1]) + (v[2] + v[3]); }

    // The filter. Every sample that matters (one that saw something, or one under the
    // filter of a pixel that did) is resolved once and weighed for each pixel it can
    // reach: by its column and row weights for a separable filter, else by the 2-D weight
    // of each pixel, computed as the pixel sums the cell. The arrays hold a cell's samples side by side (value c of sample s at
    // [c][s], padded to whole lanes with zeros), so each bucket pixel sums the cells
    // around it a lane of samples at a time. Cells are prepared a row at a time into a
    // ring of the 2 * margin + 1 rows the current pixel row needs, which keeps the
    // filter's memory small. Pixels with nothing visible under the filter stay empty.
    void filterBucket(Buffer& b) {
        const int per = 4 + aovFloats;
        const int bwid = b.bucketX1 - b.bucketX0, bhgt = b.bucketY1 - b.bucketY0;
        b.acc.assign(size_t(bwid) * size_t(bhgt) * size_t(per), 0.0f);
        b.wsum.assign(size_t(bwid) * size_t(bhgt), 0.0f);
        if (std::find(b.touched.begin(), b.touched.end(), uint8_t(1)) == b.touched.end()) return;
        const int r = margin;   // the reach in pixels, both ways
        const int nX = 2 * r + 1, nY = 2 * r + 1;
        const bool separable = filter.separable();
        // Weight rows kept per cell: a separable filter's column and row weights serve
        // every pixel around the cell; a 2-D weight serves one pixel once, so it is
        // computed where it is summed (kept, they would take (2r + 1)^3 rows of cells).
        const int perCell = separable ? nX + nY : 0;
        const size_t pw = size_t(b.pw);
        const size_t n = size_t((spp + kLanes - 1) / kLanes * kLanes);   // a row, in whole lanes
        auto touched = [&](int i, int j) { return b.touched[size_t(j) * pw + size_t(i)] != 0; };
        // Which cells matter: a cell with a visible point, or one within the filter of a
        // bucket pixel with one.
        b.needed.assign(pw * size_t(b.ph), 0);
        for (int j = r; j < r + bhgt; ++j)
            for (int i = r; i < r + bwid; ++i) {
                bool any = false;
                for (int v = j - r; v <= j + r && !any; ++v)
                    for (int u = i - r; u <= i + r && !any; ++u) any = touched(u, v);
                if (!any) continue;
                for (int v = j - r; v <= j + r; ++v)
                    for (int u = i - r; u <= i + r; ++u) b.needed[size_t(v) * pw + size_t(u)] = 1;
            }
        // Zeros in the padding lanes, set once: rows are only written up to spp.
        b.weights.assign(size_t(nY) * pw * size_t(perCell) * n, 0.0f);
        b.values.assign(size_t(nY) * pw * size_t(per) * n, 0.0f);
        auto weightsOf = [&](int i, int j) { return &b.weights[((size_t(j % nY) * pw + size_t(i)) * size_t(perCell)) * n]; };
        auto valuesOf = [&](int i, int j) { return &b.values[((size_t(j % nY) * pw + size_t(i)) * size_t(per)) * n]; };
        std::vector<float> value(static_cast<size_t>(per));
        std::vector<const TransNode*> tmp;
        // Weights and values of the cells of buffer row j, into its ring row.
        auto prepare = [&](int j) {
            for (int i = 0; i < b.pw; ++i) {
                const size_t cell = size_t(j) * pw + size_t(i);
                if (!b.needed[cell]) continue;
                if (separable) {
                    const float* xs = &b.xy[2 * cell * size_t(spp)];
                    const float* ys = xs + spp;
                    float* W = weightsOf(i, j);
                    // Pixel (i - r + d) of the buffer is weight row d of the cell.
                    const float cx = float(b.px0 + i - r) + 0.5f, cy = float(b.py0 + j - r) + 0.5f;
                    for (int d = 0; d < nX; ++d)
                        for (int s = 0; s < spp; ++s) W[size_t(d) * n + size_t(s)] = filter.weightX(xs[s] - (cx + float(d)));
                    for (int d = 0; d < nY; ++d)
                        for (int s = 0; s < spp; ++s) W[size_t(nX + d) * n + size_t(s)] = filter.weightY(ys[s] - (cy + float(d)));
                }
                if (!b.touched[cell]) continue;
                float* V = valuesOf(i, j);
                for (int s = 0; s < spp; ++s) {
                    resolveSample(b, cell * size_t(spp) + size_t(s), value.data(), value[3], value.data() + 4, tmp);
                    for (int c = 0; c < per; ++c) V[size_t(c) * n + size_t(s)] = value[size_t(c)];
                }
            }
        };
        for (int j = 0; j < 2 * r; ++j) prepare(j);
        // Per pixel, four lanes sum the samples of every cell around it; they are added last.
        b.lanes.resize(size_t(per) + 1);
        Lane4* lw = b.lanes.data();
        Lane4* la = lw + 1;
        std::vector<float> pair(n, 0.0f);   // a cell's 2-D weights for one pixel (zero padded)
        for (int j = r; j < r + bhgt; ++j) {
            prepare(j + r);
            for (int i = r; i < r + bwid; ++i) {
                if (!b.needed[size_t(j) * pw + size_t(i)]) continue;
                bool any = false;
                for (int v = j - r; v <= j + r && !any; ++v)
                    for (int u = i - r; u <= i + r && !any; ++u) any = touched(u, v);
                if (!any) continue;
                std::fill(lw, lw + per + 1, Lane4{0, 0, 0, 0});
                const float cx = float(b.px0 + i) + 0.5f, cy = float(b.py0 + j) + 0.5f;   // the pixel's centre
                for (int v = j - r; v <= j + r; ++v)
                    for (int u = i - r; u <= i + r; ++u) {
                        const float* V = touched(u, v) ? valuesOf(u, v) : nullptr;
                        if (separable) {
                            const float* W = weightsOf(u, v);
                            const int dx = i - u + r, dy = j - v + r;   // this pixel's weight rows
                            for (size_t l = 0; l < n; l += kLanes)
                                weighLanes(W + size_t(dx) * n + l, W + size_t(nX + dy) * n + l, V ? V + l : nullptr, n,
                                           per, lw, la);
                            continue;
                        }
                        const float* xs = &b.xy[2 * (size_t(v) * pw + size_t(u)) * size_t(spp)];
                        const float* ys = xs + spp;
                        for (int s = 0; s < spp; ++s) pair[size_t(s)] = filter.weight(xs[s] - cx, ys[s] - cy);
                        for (size_t l = 0; l < n; l += kLanes)
                            weighLanes(pair.data() + l, nullptr, V ? V + l : nullptr, n, per, lw, la);
                    }
                const size_t at = size_t(j - r) * size_t(bwid) + size_t(i - r);
                b.wsum[at] = total(*lw);
                for (int c = 0; c < per; ++c) b.acc[at * size_t(per) + size_t(c)] = total(la[c]);
            }
        }
    }

    // The pixels of the bucket: filtered colour, alpha and outputs, and the depth filter
    // over each pixel's own samples.
    void resolveBucket(Buffer& b) {
        filterBucket(b);
        const int per = 4 + aovFloats;
        const int bwid = b.bucketX1 - b.bucketX0;
        const FrameBuffer::Channel* zc = out->find("z");
        const FrameBuffer::Channel* cc = out->find("Ci");
        const FrameBuffer::Channel* ac = out->find("a");
        std::vector<const FrameBuffer::Channel*> aovChannels;
        for (const auto& ch : aovs) aovChannels.push_back(out->find(ch.name));
        for (int py = b.bucketY0; py < b.bucketY1; ++py)
            for (int px = b.bucketX0; px < b.bucketX1; ++px) {
                const size_t at = size_t(py - b.bucketY0) * size_t(bwid) + size_t(px - b.bucketX0);
                const float* a = &b.acc[at * size_t(per)];
                float* o = out->pixel(px, py);
                float inv = b.wsum[at] != 0 ? 1.0f / b.wsum[at] : 0.0f;
                for (int c = 0; c < 3; ++c) o[cc->offset + c] = a[c] * inv;
                o[ac->offset] = a[3] * inv;
                for (size_t n = 0; n < aovs.size(); ++n)
                    for (int c = 0; c < aovs[n].components; ++c)
                        o[aovChannels[n]->offset + c] = a[4 + aovs[n].offset + c] * inv;
                // Depth: the depth filter over this pixel's own samples.
                const size_t base = (size_t(py - b.py0) * size_t(b.pw) + size_t(px - b.px0)) * size_t(spp);
                const float* d = &b.depth[base];
                float z;
                if (depthFilter == DepthFilter::Max) {
                    z = 0;
                    for (int s = 0; s < spp; ++s) z = std::max(z, d[s]);
                } else if (depthFilter == DepthFilter::Average) {
                    double sum = 0;
                    int cnt = 0;
                    for (int s = 0; s < spp; ++s)
                        if (d[s] < kInf) sum += d[s], ++cnt;
                    z = cnt ? float(sum / cnt) : kInf;
                } else if (midpoint) {
                    z = kInf;
                    for (int s = 0; s < spp; ++s) {
                        float behind = b.second[base + size_t(s)];
                        z = std::min(z, behind < kInf ? 0.5f * (d[s] + behind) : d[s]);
                    }
                } else {
                    z = kInf;
                    for (int s = 0; s < spp; ++s) z = std::min(z, d[s]);
                }
                o[zc->offset] = z < kInf ? z : std::numeric_limits<float>::max();
            }
    }
    void processBucket(int bx, int by) {
        BucketState& bs = *buckets[size_t(by * nbx + bx)];
        auto& slot = buffers.local();
        if (!slot) slot = std::make_unique<BufferSlot>();
        Buffer& buf = slot->buffer;
        initBuffer(buf, bx, by);
        std::vector<std::shared_ptr<const SampledGrid>> grids;
        std::vector<PieceTask> pieces;
        {
            std::lock_guard<std::mutex> lock(bs.mutex);
            grids.swap(bs.grids);
            pieces.swap(bs.pieces);
        }
        // Grids from earlier buckets first: they make the occlusion test stronger. The
        // order is the grids' own (primitive, then split path), not the order the other
        // buckets' workers handed them over in, so that a sample seeing two grids at the
        // same depth takes the same one whatever the threads did.
        std::sort(grids.begin(), grids.end(),
                  [](const auto& a, const auto& c) { return a->id != c->id ? a->id < c->id : a->path < c->path; });
        for (const auto& g : grids) {
            auto timing = timer(RenderStats::Sample);
            sampleGrid(buf, *g);
            if (g.use_count() == 1 && g->counted) liveGridBytes.fetch_sub(g->bytes());
        }
        grids.clear();
        // Pieces front to back (a stable order: depth, then primitive, then split path).
        auto later = [](const PieceTask& a, const PieceTask& c) {
            if (a.zmin != c.zmin) return a.zmin > c.zmin;
            if (a.prim->id != c.prim->id) return a.prim->id > c.prim->id;
            return a.path > c.path;
        };
        for (auto& p : pieces) p.zmin = cameraBound(p).min.z;
        std::make_heap(pieces.begin(), pieces.end(), later);
        std::vector<PieceTask> produced;
        while (!pieces.empty()) {
            std::pop_heap(pieces.begin(), pieces.end(), later);
            PieceTask t = std::move(pieces.back());
            pieces.pop_back();
            produced.clear();
            processPiece(std::move(t), bx, by, buf, produced);
            for (auto& c : produced) {
                c.zmin = cameraBound(c).min.z;
                pieces.push_back(std::move(c));
                std::push_heap(pieces.begin(), pieces.end(), later);
            }
        }
        {
            auto timing = timer(RenderStats::Resolve);
            resolveBucket(buf);
        }
        stats.samplesHit.fetch_add(buf.hits, std::memory_order_relaxed);
    }

    void run(tbb::task_group& tg, int bx, int by) {
        processBucket(bx, by);
        int done = ++finished;
        if (progress) {
            int pct = int(100.0 * done / (nbx * nby));
            std::lock_guard<std::mutex> lock(warnMutex);
            if (pct != lastPercent) {
                lastPercent = pct;
                progress(pct, progressUser);
            }
        }
        // The wavefront: the right and lower neighbours wait for this one.
        auto release = [&](int x, int y) {
            if (x >= nbx || y >= nby) return;
            if (--buckets[size_t(y * nbx + x)]->waiting == 0) tg.run([this, &tg, x, y] { run(tg, x, y); });
        };
        release(bx + 1, by);
        release(bx, by + 1);
    }
};

Hider::Hider(const Scene& scene, ShadingSystem& shading, DiagnosticSink& diags)
    : scene_(scene), shading_(shading), diags_(diags) {}

Hider::~Hider() = default;

bool Hider::render(FrameBuffer& out, void (*progress)(int, void*), void* user) {
    auto start = std::chrono::steady_clock::now();
    Impl im(scene_, shading_, diags_, stats_);
    const Camera& cam = im.cam;
    const RenderOptions& opt = scene_.options;
    im.progress = progress;
    im.progressUser = user;
    cam.cropPixels(im.cx0, im.cx1, im.cy0, im.cy1);
    im.bw = std::max(1, opt.bucketSize[0]);
    im.bh = std::max(1, opt.bucketSize[1]);
    im.nbx = std::max(1, (im.cx1 - im.cx0 + im.bw - 1) / im.bw);
    im.nby = std::max(1, (im.cy1 - im.cy0 + im.bh - 1) / im.bh);
    im.margin = int(std::ceil(std::max(im.filter.radiusX(), im.filter.radiusY()) - 0.5f));
    im.sx = std::max(1, opt.pixelSamples[0]);
    im.sy = std::max(1, opt.pixelSamples[1]);
    im.spp = im.sx * im.sy;
    im.timeStep = coprimeStep(im.spp, im.spp / 2 + 1);
    im.lensStep = coprimeStep(im.spp, im.spp / 3 + 2);
    im.nearZ = cam.perspective ? std::max(cam.nearClip, 1e-4f) : cam.nearClip;
    im.farZ = cam.farClip;
    im.eyeZ = cam.perspective ? std::min(im.nearZ, 1e-4f) : -kInf;
    im.motion = cam.shutter[1] > cam.shutter[0];
    im.depthFilter = opt.depthFilter == "max"        ? Impl::DepthFilter::Max
                     : opt.depthFilter == "average"  ? Impl::DepthFilter::Average
                     : opt.depthFilter == "midpoint" ? Impl::DepthFilter::Midpoint
                                                     : Impl::DepthFilter::Min;
    im.midpoint = im.depthFilter == Impl::DepthFilter::Midpoint;

    // The frame buffer: Ci, a, z, then the output variables the displays ask for.
    out = FrameBuffer();
    out.x0 = im.cx0, out.y0 = im.cy0, out.width = im.cx1 - im.cx0, out.height = im.cy1 - im.cy0;
    out.channels = {{"Ci", 3, 0}, {"a", 1, 3}, {"z", 1, 4}};
    int offset = 5;
    for (const auto& d : opt.displays)
        for (const auto& ch : d.channels) {
            if (out.find(ch.name)) continue;
            FrameBuffer::Channel c{ch.name, ch.components, offset};
            out.channels.push_back(c);
            FrameBuffer::Channel a{ch.name, ch.components, im.aovFloats};
            im.aovs.push_back(a);
            im.aovFloats += ch.components;
            offset += ch.components;
        }
    out.stride = offset;
    out.data.assign(size_t(out.width) * size_t(out.height) * size_t(out.stride), 0.0f);
    im.out = &out;
    if (out.width <= 0 || out.height <= 0) return true;

    im.buckets.resize(size_t(im.nbx) * size_t(im.nby));
    for (int y = 0; y < im.nby; ++y)
        for (int x = 0; x < im.nbx; ++x) {
            im.buckets[size_t(y * im.nbx + x)] = std::make_unique<BucketState>();
            im.buckets[size_t(y * im.nbx + x)]->waiting = (x > 0) + (y > 0);
        }
    // Every primitive's surfaces go to the bucket of their bound's top-left corner.
    for (const auto& prim : scene_.primitives)
        for (const auto& s : prim.surfaces) {
            PieceTask t;
            t.piece.surface = s;
            t.prim = &prim;
            t.rx0 = 0, t.rx1 = im.nbx - 1, t.ry0 = 0, t.ry1 = im.nby - 1;
            Bound3 cb = im.cameraBound(t);
            if (cb.empty() || cb.max.z < im.nearZ || cb.min.z > im.farZ) {
                stats_.culledOffscreen.fetch_add(1);
                continue;
            }
            int bx0 = 0, by0 = 0, bx1, by1;
            if (!(cam.perspective && cb.min.z < im.eyeZ)) {
                float x0, x1, y0, y1;
                im.rasterRect(cb, x0, x1, y0, y1);
                if (!im.bucketRange(x0, x1, y0, y1, bx0, bx1, by0, by1)) {
                    stats_.culledOffscreen.fetch_add(1);
                    continue;
                }
            }
            im.buckets[size_t(by0 * im.nbx + bx0)]->pieces.push_back(std::move(t));
        }

    std::unique_ptr<tbb::global_control> limit;
    if (opt.threads > 0)
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(opt.threads));
    tbb::task_group tg;
    tg.run([&] { im.run(tg, 0, 0); });
    tg.wait();
    for (auto& c : im.contexts)
        if (c) {
            stats_.lightRuns += c->stats().lightRuns;
            stats_.shaderInstructions += c->stats().instructions;
            stats_.nonFinite += c->stats().nonFinite;
        }
    stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return true;
}

}  // namespace ribbon
