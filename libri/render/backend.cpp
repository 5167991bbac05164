#include "libri/render/backend.h"

#include "libri/render/image_module.h"

#include "libgeom/general_polygons.h"
#include "libgeom/nurbs.h"
#include "libgeom/patches.h"
#include "libgeom/quadrics.h"
#include "libgeom/subdivision.h"
#include "libri/render/display.h"
#include "libri/render/dspy.h"
#include "libri/render/filters.h"
#include "libri/render/procedurals.h"
#include "libri/render/scene_prims.h"
#include "libri/state/procedural.h"

#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace ribbon {

namespace {

// Our CubicBasis (libshade/base/basis.h) from the attribute's basis record.
CubicBasis toBasis(const Basis& b) {
    CubicBasis out;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) out.m[i][j] = b.matrix(i, j);
    out.step = b.step;
    return out;
}

float paramFloat(const Param* p, float fallback) {
    if (!p) return fallback;
    if (!p->floats.empty()) return p->floats[0];
    if (!p->ints.empty()) return float(p->ints[0]);
    return fallback;
}

std::string paramString(const Param* p, const std::string& fallback) {
    return (p && !p->strings.empty()) ? p->strings[0] : fallback;
}

// The length a unit vector of a space has in camera space (for displacement bounds).
float scaleOf(const Matrix4& m) {
    return std::cbrt(std::fabs(m.determinant()));
}

// The imager shader over the filtered pixels, before exposure and quantization: Ci
// (premultiplied, as the displays get it), Oi = alpha = the pixel's alpha, P the pixel
// centre in raster space; its Ci and Oi (averaged into alpha) are written back. Rows go in batches of about 4096 points, so derivatives
// along both directions are those of neighbouring pixels.
bool applyImager(ShadingSystem& shading, const ShaderInstance& imager, FrameBuffer& fb, const Camera& cam) {
    const FrameBuffer::Channel* ci = fb.find("Ci");
    const FrameBuffer::Channel* ca = fb.find("a");
    if (!ci || fb.width <= 0 || fb.height <= 0) return true;
    ShadingContext ctx(shading);
    int rows = std::max(1, 4096 / fb.width);
    bool ok = true;
    for (int y0 = fb.y0; y0 < fb.y0 + fb.height && ok; y0 += rows) {
        int nv = std::min(rows, fb.y0 + fb.height - y0), nu = fb.width, n = nu * nv;
        std::vector<float> P(size_t(3 * n)), C(size_t(3 * n)), O(size_t(3 * n)), alpha(static_cast<size_t>(n));
        for (int j = 0; j < nv; ++j)
            for (int i = 0; i < nu; ++i) {
                int k = j * nu + i;
                const float* px = fb.pixel(fb.x0 + i, y0 + j);
                float a = ca ? px[ca->offset] : 1.0f;
                P[size_t(k)] = float(fb.x0 + i) + 0.5f, P[size_t(n + k)] = float(y0 + j) + 0.5f, P[size_t(2 * n + k)] = 0;
                for (int c = 0; c < 3; ++c) C[size_t(c * n + k)] = px[ci->offset + c], O[size_t(c * n + k)] = a;
                alpha[size_t(k)] = a;
            }
        float one[1] = {1}, ncomps[1] = {3}, time[1] = {cam.shutter[0]}, dtime[1] = {cam.shutter[1] - cam.shutter[0]};
        RegularGridTopology topo(nu, nv, 1, 1);
        ShadingPoints pts;
        pts.count = n;
        pts.topology = &topo;
        pts.global(Global::P) = {P.data(), true};
        pts.global(Global::Ci) = {C.data(), true};
        pts.global(Global::Oi) = {O.data(), true};
        pts.global(Global::alpha) = {alpha.data(), true};
        pts.global(Global::du) = {one, false};
        pts.global(Global::dv) = {one, false};
        pts.global(Global::ncomps) = {ncomps, false};
        pts.global(Global::time) = {time, false};
        pts.global(Global::dtime) = {dtime, false};
        ctx.beginBatch(pts);
        ok = ctx.run(imager);
        ctx.endBatch();
        for (int j = 0; j < nv; ++j)
            for (int i = 0; i < nu; ++i) {
                int k = j * nu + i;
                float* px = fb.pixel(fb.x0 + i, y0 + j);
                for (int c = 0; c < 3; ++c) px[ci->offset + c] = C[size_t(c * n + k)];
                // alpha is read-only to imagers: the written alpha is their output Oi.
                if (ca) px[ca->offset] = (O[size_t(k)] + O[size_t(n + k)] + O[size_t(2 * n + k)]) / 3;
            }
    }
    return ok;
}

// Attribute "trimcurve" "sense" "outside": the trim loops keep what is inside them.
bool trimKeepsInside(const Attributes& a) { return paramString(a.attribute("trimcurve:sense"), "inside") == "outside"; }

}  // namespace

StateConfig defaultStateConfig() {
    StateConfig config;
    // The shaders beside the executable (<prefix>/bin/../share/ribbon/shaders, or a build
    // tree's <build>/bin/../shaders), else the folder this build put them in.
    std::string shaders = RIBBON_BUILD_SHADER_DIR;
    std::error_code ec;
    auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        auto root = exe.parent_path().parent_path();
        for (auto dir : {root / "share" / "ribbon" / "shaders", root / "shaders"})
            if (std::filesystem::exists(dir / "plastic.slo", ec)) {
                shaders = dir.string();
                break;
            }
    }
    // As with PRMan, the current folder comes first.
    config.standardSearchPaths["shader"] = ".:" + shaders;
    config.standardSearchPaths["display"] = standardDisplayPath();
    for (auto [kind, env] : {std::pair<const char*, const char*>{"shader", "RIBBON_SHADERPATH"},
                             {"texture", "RIBBON_TEXTUREPATH"},
                             {"display", "RIBBON_DISPLAYPATH"},
                             {"archive", "RIBBON_ARCHIVEPATH"},
                             {"procedural", "RIBBON_PROCEDURALPATH"}})
        if (const char* v = std::getenv(env)) {
            std::string path = v;
            auto it = config.standardSearchPaths.find(kind);
            std::string builtIn = it != config.standardSearchPaths.end() ? it->second : ".";
            for (size_t at = path.find('@'); at != std::string::npos; at = path.find('@', at + builtIn.size()))
                path.replace(at, 1, builtIn);
            config.standardSearchPaths[kind] = path;
        }
    return config;
}

ReyesBackend::ReyesBackend(DiagnosticSink& diags, RenderConfig config) : diags_(diags), config_(std::move(config)) {}

ReyesBackend::~ReyesBackend() = default;

std::shared_ptr<const LoadedShader> ReyesBackend::findShader(const std::string& name, const SourceLoc& loc) {
    auto it = shaders_.find(name);
    if (it != shaders_.end()) return it->second;
    std::shared_ptr<const LoadedShader> found;
    std::string file = name;
    if (file.size() < 4 || file.compare(file.size() - 4, 4, ".slo") != 0) file += ".slo";
    bool absolute = !file.empty() && (file[0] == '/' || file[0] == '.');
    std::vector<std::string> candidates;
    if (absolute) candidates.push_back(file);
    else
        for (const auto& dir : shaderPath_) candidates.push_back((dir.empty() ? "." : dir) + "/" + file);
    bool exists = false;   // found but unusable: the shading system said why
    for (const auto& c : candidates) {
        std::ifstream probe(c);
        if (!probe) continue;
        found = shading_->loadFile(c);
        exists = true;
        break;
    }
    if (!found && exists) failed_ = true;
    if (!found && !exists) {
        std::string where;
        for (const auto& d : shaderPath_) where += (where.empty() ? "" : ":") + d;
        diags_.error(loc, "shader \"" + name + "\" not found (looked for " + file + " on the shader search path \"" +
                              where + "\")",
                     45 /* RIE_NOSHADER */);
        failed_ = true;
    }
    shaders_[name] = found;
    return found;
}

std::shared_ptr<ShaderInstance> ReyesBackend::instance(const ShaderBinding& binding, ShaderType want,
                                                       const Attributes& attr) {
    (void)attr;
    auto it = instances_.find(&binding);
    if (it != instances_.end()) return it->second;
    std::shared_ptr<ShaderInstance> inst;
    auto sh = findShader(binding.name.str(), binding.loc);
    if (sh) {
        if (sh->type() != want) {
            diags_.error(binding.loc, "\"" + binding.name.str() + "\" is a " + shaderTypeName(sh->type()) +
                                          " shader, not a " + shaderTypeName(want) + " shader",
                         45);
            failed_ = true;
        } else {
            Matrix4 shaderToCamera = binding.shaderToWorld.first() * frame_->worldToCamera.first();
            inst = shading_->instantiate(sh, binding.params, shaderToCamera, binding.loc);
        }
    }
    instances_[&binding] = inst;
    return inst;
}

void ReyesBackend::worldBegin(const std::shared_ptr<const FrameSetup>& frame) {
    frame_ = frame;
    const Options& o = *frame->options;
    scene_ = std::make_unique<Scene>();
    nextId_ = 1;
    services_ = std::make_unique<RenderServices>(diags_);
    shading_ = std::make_unique<ShadingSystem>(*services_, diags_);
    if (config_.onPrint) services_->setMessageSink(config_.onPrint);
    shaders_.clear();
    instances_.clear();
    lights_.clear();
    objects_.clear();
    keepAlive_.clear();
    instanceSurfaces_.clear();
    surfacesConverted_ = surfacesShared_ = 0;
    unsupported_.clear();
    shaderPath_ = o.searchPath("shader");
    shading_->setPluginSearchPath(shaderPath_);   // RSL plugins and shadeops live beside the shaders
    std::string texturePath;
    for (const auto& dir : o.searchPath("texture")) texturePath += (texturePath.empty() ? "" : ":") + dir;
    if (!texturePath.empty()) services_->setTextureSearchPath(texturePath);
    if (const Param* m = o.dictionary.find(Symbol("limits"), Symbol("texturememory")))
        services_->setTextureMemory(paramFloat(m, services_->textures().memoryLimit()));
    if (const Param* m = o.dictionary.find(Symbol("limits"), Symbol("shaderloops")))
        shading_->setLoopLimit(long(paramFloat(m, float(shading_->loopLimit()))));
    if (const Param* b = o.dictionary.find(Symbol("shadow"), Symbol("bias")))
        services_->setShadowBias(paramFloat(b, services_->textures().shadowBias()));

    // Camera.
    Camera& cam = scene_->camera;
    cam.xres = std::max(1, o.xResolution);
    cam.yres = std::max(1, o.yResolution);
    cam.pixelAspect = o.pixelAspectRatio;
    o.screenWindow(cam.screen);
    for (int i = 0; i < 4; ++i) cam.crop[i] = config_.crop ? config_.cropWindow[i] : o.cropWindow[i];
    if (o.projection == Symbol("perspective")) {
        cam.perspective = true;
        cam.fov = o.fieldOfView();
    } else if (o.projection != Symbol("orthographic")) {
        diags_.warning({}, "Projection \"" + o.projection.str() + "\" is not supported; orthographic used");
    }
    cam.nearClip = o.nearClip;
    cam.farClip = o.farClip;
    cam.fstop = o.fStop;
    cam.focalLength = o.focalLength;
    cam.focalDistance = o.focalDistance;
    cam.shutter[0] = o.shutterOpen;
    cam.shutter[1] = o.shutterClose;
    cam.worldToCamera = frame->worldToCamera.matrices;
    cam.cameraTimes = frame->worldToCamera.times.empty() ? std::vector<float>{o.shutterOpen} : frame->worldToCamera.times;
    for (const auto& p : o.clippingPlanes) cam.clipPlanes.push_back({p.point, p.normal});

    // Options of the hider and the displays.
    RenderOptions& ro = scene_->options;
    ro.pixelSamples[0] = std::max(1, int(o.pixelSamples[0]));
    ro.pixelSamples[1] = std::max(1, int(o.pixelSamples[1]));
    ro.filter.name = o.pixelFilter.str();
    if (!findPixelFilter(ro.filter.name)) {
        diags_.warning({}, "PixelFilter \"" + ro.filter.name + "\" is unknown; gaussian used");
        ro.filter.name = "gaussian";
    }
    ro.filter.width[0] = o.filterWidth[0];
    ro.filter.width[1] = o.filterWidth[1];
    ro.exposureGain = o.exposureGain;
    ro.exposureGamma = o.exposureGamma;
    ro.quantizeOne = float(o.colorQuantize.one);
    ro.quantizeMin = float(o.colorQuantize.min);
    ro.quantizeMax = float(o.colorQuantize.max);
    ro.ditherAmplitude = o.colorQuantize.dither;
    if (const Param* b = o.dictionary.find(Symbol("limits"), Symbol("bucketsize")); b && b->ints.size() >= 2) {
        ro.bucketSize[0] = std::max(1, b->ints[0]);
        ro.bucketSize[1] = std::max(1, b->ints[1]);
    }
    ro.gridSize = int(paramFloat(o.dictionary.find(Symbol("limits"), Symbol("gridsize")), 256));
    ro.eyeSplits = int(paramFloat(o.dictionary.find(Symbol("limits"), Symbol("eyesplits")), 10));
    if (const Param* t = o.dictionary.find(Symbol("limits"), Symbol("othreshold")); t && t->floats.size() >= 3)
        for (int i = 0; i < 3; ++i) ro.opacityThreshold[i] = t->floats[size_t(i)];
    if (const Param* j = o.hiderParams.find("jitter")) ro.jitter = paramFloat(j, 1) != 0;
    ro.depthFilter = paramString(o.hiderParams.find("depthfilter"), "min");
    if (o.hider != Symbol("hidden"))
        diags_.warning({}, "Hider \"" + o.hider.str() + "\" is not supported yet; the hidden hider renders");
    ro.displaySearchPath = o.searchPath("display");
    ro.threads = config_.threads;
    ro.progress = config_.progress;
    // DisplayChannel declarations type the output variables displays name bare.
    std::map<std::string, ParamType> declaredChannels;
    for (const DisplayChannelSpec& dc : o.displayChannels)
        if (dc.decl.declared) declaredChannels[dc.name.str()] = dc.decl.type;
    for (const auto& d : o.displays) {
        OutputDisplay od;
        od.name = d.name;
        od.driver = config_.displayType.empty() ? d.type.str() : config_.displayType;
        od.mode = d.mode;
        od.loc = d.loc;
        std::string why;
        if (!parseDisplayMode(d.mode, od.channels, why, &declaredChannels)) {
            diags_.error(d.loc, "Display \"" + d.name + "\": " + why);
            failed_ = true;
            continue;
        }
        if (const Param* q = d.params.find("quantize"); q && q->floats.size() >= 4) {
            od.quantizeSet = true;
            for (int i = 0; i < 4; ++i) od.quantize[i] = q->floats[size_t(i)];
            // quantize is "zero one min max": keep "one min max".
            od.quantize[0] = q->floats[1], od.quantize[1] = q->floats[2], od.quantize[2] = q->floats[3];
        }
        if (const Param* dt = d.params.find("dither")) od.dither = paramFloat(dt, od.dither);
        od.params = d.params;
        ro.displays.push_back(std::move(od));
    }
    if (o.imager) ro.imager = instance(*o.imager, ShaderType::Imager, *defaultAttributes());
    services_->setCamera(cam);
    services_->setAttributeLookup([](const void* state, const std::string& name, Param& out) {
        const auto* a = static_cast<const Attributes*>(state);
        if (!a) return false;
        if (const Param* p = a->attribute(name)) {
            out = *p;
            return true;
        }
        out = Param();
        out.decl.declared = true;
        out.decl.type = ParamType::Float;
        if (name == "ShadingRate" || name == "Ri:ShadingRate") out.floats = {a->shadingRate};
        else if (name == "Sides" || name == "Ri:Sides") out.floats = {float(a->sides)};
        else if (name == "Matte" || name == "Ri:Matte") out.floats = {a->matte ? 1.0f : 0.0f};
        else if (name == "Ri:Color" || name == "Ri:Opacity") {
            out.decl.type = ParamType::Color;
            const auto& c = name == "Ri:Color" ? a->color : a->opacity;
            out.floats.assign(c.begin(), c.end());
        } else if (name == "identifier:name") {
            out.decl.type = ParamType::String;
            out.strings = {a->identifier()};
        } else {
            return false;
        }
        return true;
    });
    for (const auto& [name, xf] : frame->standardSpaces) services_->defineSpace(name.str(), xf.first());
}

void ReyesBackend::light(const std::shared_ptr<const LightSource>& light) {
    if (!scene_) return;
    keepAlive_.push_back(light->attributes);
    auto inst = instance(light->shader, ShaderType::Light, *light->attributes);
    if (inst) lights_[light->id] = inst;
    if (light->area) diags_.warning(light->shader.loc, "AreaLightSource \"" + light->shader.name.str() +
                                                           "\" renders as a light at its origin; area lights "
                                                           "need ray tracing");
}

std::shared_ptr<const ObjectAttributes> ReyesBackend::objectAttributes(const std::shared_ptr<const Attributes>& ap,
                                                                       const SourceLoc& loc) {
    auto it = objects_.find(ap.get());
    if (it != objects_.end()) return it->second;
    const Attributes& a = *ap;
    keepAlive_.push_back(ap);
    auto oa = std::make_shared<ObjectAttributes>();
    if (a.surface) oa->surface = instance(*a.surface, ShaderType::Surface, a);
    if (a.displacement) oa->displacement = instance(*a.displacement, ShaderType::Displacement, a);
    if (a.atmosphere) oa->atmosphere = instance(*a.atmosphere, ShaderType::Volume, a);
    if (a.lights)
        for (const auto& l : *a.lights) {
            auto li = lights_.find(l->id);
            if (li != lights_.end() && li->second) oa->lights.push_back(li->second.get());
        }
    oa->shadingRate = a.shadingRate;
    oa->smoothShading = a.shadingInterpolation == Symbol("smooth");
    oa->sides = a.sides;
    oa->matte = a.matte;
    oa->binaryDicing = paramFloat(a.attribute("dice:binary"), 0) != 0;
    oa->rasterOrient = paramFloat(a.attribute("dice:rasterorient"), 1) != 0;
    oa->cullHidden = paramFloat(a.attribute("cull:hidden"), 1) != 0;
    oa->cullBackfacing = paramFloat(a.attribute("cull:backfacing"), 1) != 0;
    oa->name = a.identifier();
    oa->loc = loc;
    oa->renderState = ap.get();
    // displacementbound "sphere" r in "coordinatesystem" (object by default), in camera units.
    float r = paramFloat(a.attribute("displacementbound:sphere"), 0);
    if (r > 0) {
        std::string cs = paramString(a.attribute("displacementbound:coordinatesystem"), "object");
        Matrix4 toCamera = a.objectToWorld.first() * frame_->worldToCamera.first();
        if (cs == "world") toCamera = frame_->worldToCamera.first();
        else if (cs == "camera") toCamera = Matrix4();
        else if (cs == "shader" && a.surface) toCamera = a.surface->shaderToWorld.first() * frame_->worldToCamera.first();
        else if (cs != "object") {
            if (const TransformSamples* t = a.coordinateSystem(Symbol(cs))) toCamera = t->first() * frame_->worldToCamera.first();
            else diags_.warning(loc, "displacementbound: unknown coordinate system \"" + cs + "\"; object space used");
        }
        oa->displacementBound = r * scaleOf(toCamera);
    }
    objects_[ap.get()] = oa;
    return oa;
}

bool ReyesBackend::convert(const std::shared_ptr<const Primitive>& primPtr, ScenePrimitive& out, std::string& error) {
    const Primitive& prim = *primPtr;
    const Attributes& a = *prim.attributes;
    std::vector<const ParamList*> keys;
    for (const auto& k : prim.keys) keys.push_back(&k->params);
    const RiCall& c = prim.call();
    auto quadric = [&](Quadric::Kind kind) {
        std::vector<float> args;
        for (size_t i = 0; i < c.args.size(); ++i) args.push_back(c.floatArg(i));
        auto q = std::make_shared<Quadric>(kind, args);
        for (size_t k = 1; k < prim.keys.size(); ++k) {
            std::vector<float> more;
            for (size_t i = 0; i < prim.call(k).args.size(); ++i) more.push_back(prim.call(k).floatArg(i));
            q->addKey(more);
        }
        if (!cornerPrimVars(c.params, q->primvars, error)) return false;
        out.surfaces.push_back(q);
        return true;
    };
    // Instances of one object share the surfaces of its primitives when their conversion
    // reads nothing of the instance but the calls, the bases, the trim curves and the
    // texture coordinates. Subdivision meshes (dice rates from the transform), curves,
    // points and blobbies (oriented to the camera) and procedurals are converted per
    // instance.
    bool shareable = !prim.objectHandle.empty() && !expanding_;
    switch (prim.request) {
        case RequestId::SubdivisionMesh:
        case RequestId::Curves:
        case RequestId::Points:
        case RequestId::Blobby:
        case RequestId::Procedural: shareable = false; break;
        default: break;
    }
    auto sameConversion = [&](const Primitive& other) {
        const Attributes& b = *other.attributes;
        auto sameBasis = [](const Basis& x, const Basis& y) { return x.matrix == y.matrix && x.step == y.step; };
        return other.request == prim.request && other.keys == prim.keys && sameBasis(a.uBasis, b.uBasis) &&
               sameBasis(a.vBasis, b.vBasis) && a.trimCurves == b.trimCurves &&
               trimKeepsInside(a) == trimKeepsInside(b) &&
               std::equal(std::begin(a.textureCoordinates), std::end(a.textureCoordinates), std::begin(b.textureCoordinates));
    };
    bool shared = false;
    if (shareable) {
        auto [first, last] = instanceSurfaces_.equal_range(&c);
        for (auto it = first; it != last && !shared; ++it)
            if (sameConversion(*it->second.prim)) {
                out.surfaces = it->second.surfaces;
                surfacesShared_ += out.surfaces.size();
                shared = true;
            }
    }
    bool ok = true;
    if (!shared) switch (prim.request) {
        case RequestId::Sphere: ok = quadric(Quadric::Kind::Sphere); break;
        case RequestId::Cone: ok = quadric(Quadric::Kind::Cone); break;
        case RequestId::Cylinder: ok = quadric(Quadric::Kind::Cylinder); break;
        case RequestId::Hyperboloid: ok = quadric(Quadric::Kind::Hyperboloid); break;
        case RequestId::Paraboloid: ok = quadric(Quadric::Kind::Paraboloid); break;
        case RequestId::Disk: ok = quadric(Quadric::Kind::Disk); break;
        case RequestId::Torus: ok = quadric(Quadric::Kind::Torus); break;
        case RequestId::Polygon: {
            const Param* P = c.params.find("P");
            int n = P ? int(P->floats.size() / 3) : 0;
            if (!P) P = c.params.find("Pw"), n = P ? int(P->floats.size() / 4) : 0;
            std::vector<int> verts;
            for (int i = 0; i < n; ++i) verts.push_back(i);
            ok = makePolygons({n}, verts, keys, out.surfaces, error);
            break;
        }
        case RequestId::PointsPolygons:
            ok = makePolygons(c.intsArg(0), c.intsArg(1), keys, out.surfaces, error);
            break;
        case RequestId::Patch:
            ok = makePatch(c.stringArg(0) == "bicubic", keys, toBasis(a.uBasis), toBasis(a.vBasis), out.surfaces, error);
            break;
        case RequestId::PatchMesh: {
            PatchMeshSpec spec;
            spec.bicubic = c.stringArg(0) == "bicubic";
            spec.nu = c.intArg(1);
            spec.uPeriodic = c.stringArg(2) == "periodic";
            spec.nv = c.intArg(3);
            spec.vPeriodic = c.stringArg(4) == "periodic";
            ok = makePatchMesh(spec, keys, toBasis(a.uBasis), toBasis(a.vBasis), out.surfaces, error);
            break;
        }
        case RequestId::GeneralPolygon:
        case RequestId::PointsGeneralPolygons: {
            bool points = prim.request == RequestId::PointsGeneralPolygons;
            std::vector<int> nverts = c.intsArg(points ? 1 : 0), verts;
            if (points) verts = c.intsArg(2);
            else
                for (int n : nverts)
                    for (int k = 0; k < n; ++k) verts.push_back(int(verts.size()));
            ok = makeGeneralPolygons(points, points ? c.intsArg(0) : std::vector<int>{int(nverts.size())}, nverts, verts,
                                     keys, out.surfaces, error);
            break;
        }
        case RequestId::NuPatch: {
            NuPatchSpec spec{c.intArg(0), c.intArg(1), c.intArg(5), c.intArg(6), c.floatsArg(2), c.floatsArg(7),
                             c.floatArg(3), c.floatArg(4), c.floatArg(8), c.floatArg(9)};
            TrimCurveSpec trim;
            if (const TrimCurves* t = a.trimCurves.get())
                trim = {t->ncurves, t->order, t->n, t->knot, t->min, t->max, t->u, t->v, t->w,
                        trimKeepsInside(a)};
            ok = makeNuPatch(spec, &trim, keys, out.surfaces, error);
            break;
        }
        case RequestId::SubdivisionMesh: {
            bool tags = c.args.size() > 3;
            SubdivisionSpec spec{c.stringArg(0), c.intsArg(1), c.intsArg(2), tags ? c.stringsArg(3) : std::vector<std::string>(),
                                 tags ? c.intsArg(4) : std::vector<int>(), tags ? c.intsArg(5) : std::vector<int>(),
                                 tags ? c.floatsArg(6) : std::vector<float>()};
            ok = makeSubdivisionMesh(spec, keys, out.surfaces, error);
            break;
        }
        case RequestId::Curves:
        case RequestId::Points:
        case RequestId::Blobby:
            ok = makeSceneSurfaces(primPtr, toBasis(a.vBasis), a.shadingRate, a.objectToWorld.first() * frame_->worldToCamera.first(),
                                   scene_->camera, out.surfaces, error);
            break;
        case RequestId::Procedural: {
            const auto& b = c.floatsArg(2);
            out.surfaces.push_back(proceduralBoundSurface(b.size() >= 6 ? Bound3::fromRi(b.data()) : Bound3::infinite()));
            out.deferred = deferProcedural(primPtr, [this](const Primitive& p, float detail, int parent, auto& made) {
                expandDeferred(p, detail, parent, made);
            });
            break;
        }
        default: return false;
    }
    if (!ok) return false;
    if (!shared) {
        for (auto& s : out.surfaces)
            for (int i = 0; i < 8; ++i) s->st[i] = a.textureCoordinates[i];
        surfacesConverted_ += out.surfaces.size();
        if (shareable) instanceSurfaces_.emplace(&c, InstanceSurfaces{primPtr, out.surfaces});
    }
    // Motion: deformation keys, else the object's or the camera's transform samples.
    DiceSetup& d = out.dice;
    const TransformSamples& obj = a.objectToWorld;
    const TransformSamples& camera = frame_->worldToCamera;
    std::vector<float> times = prim.times;
    if (times.empty() && obj.moving()) times = obj.times;
    if (times.empty() && camera.moving()) times = camera.times;
    if (times.empty()) {
        d.objectToCamera = {obj.first() * camera.first()};
    } else {
        for (float t : times) d.objectToCamera.push_back(obj.at(t) * camera.at(t));
        d.times = times;
    }
    bool inside = a.orientation == Symbol("inside") || a.orientation == Symbol("rh");
    d.flipNormals = inside != (d.objectToCamera[0].determinant() < 0);
    if (prim.request == RequestId::SubdivisionMesh) {
        Camera cam = scene_->camera;
        cam.prepare();
        assignMeshDiceRates(out.surfaces, d.objectToCamera[0], cam.cameraToRaster(), cam.nearClip, float(cam.xres),
                            float(cam.yres), a.shadingRate);
    }
    for (int i = 0; i < 3; ++i) {
        d.Cs[i] = i < int(a.color.size()) ? a.color[size_t(i)] : 1.0f;
        d.Os[i] = i < int(a.opacity.size()) ? a.opacity[size_t(i)] : 1.0f;
    }
    return true;
}

bool ReyesBackend::makeScenePrimitive(const std::shared_ptr<const Primitive>& prim, ScenePrimitive& sp) {
    std::string error;
    if (!convert(prim, sp, error)) {
        if (!error.empty()) {
            diags_.error(prim->loc, error, 43 /* RIE_CONSISTENCY */);
            return false;
        }
        const char* name = requestName(prim->request);
        if (unsupported_[name]++ == 0)
            diags_.warning(prim->loc, std::string(name) + " is not rendered yet (it comes with the geometry issue); "
                                                          "skipped");
        return false;
    }
    sp.attributes = objectAttributes(prim->attributes, prim->loc);
    return true;
}

void ReyesBackend::primitive(const std::shared_ptr<const Primitive>& prim) {
    if (!scene_) return;
    ScenePrimitive sp;
    if (!makeScenePrimitive(prim, sp)) return;
    sp.id = nextId_++;
    scene_->primitives.push_back(std::move(sp));
}

void ReyesBackend::expandDeferred(const Primitive& procedural, float detail, int parent,
                                  std::vector<std::shared_ptr<const ScenePrimitive>>& out) {
    // Expansions run on the hider's threads, one at a time: they share the backend's
    // shader, attribute and light tables.
    std::lock_guard<std::mutex> lock(expandMutex_);
    struct Collect : RenderBackend {
        ReyesBackend& b;
        int parent;
        std::vector<std::shared_ptr<const ScenePrimitive>>& out;
        Collect(ReyesBackend& be, int p, std::vector<std::shared_ptr<const ScenePrimitive>>& o) : b(be), parent(p), out(o) {}
        void worldBegin(const std::shared_ptr<const FrameSetup>&) override {}
        void light(const std::shared_ptr<const LightSource>& l) override { b.light(l); }
        void primitive(const std::shared_ptr<const Primitive>& prim) override {
            auto sp = std::make_shared<ScenePrimitive>();
            if (!b.makeScenePrimitive(prim, *sp)) return;
            sp->id = childPrimitiveId(parent, out.size());
            out.push_back(std::move(sp));
        }
        void worldEnd() override {}
    } collect(*this, parent, out);
    expanding_ = true;   // what a procedural makes is freed after; it is not cached
    expandProcedural(procedural, detail, collect, diags_);
    expanding_ = false;
}

void ReyesBackend::worldEnd() {
    if (!scene_) return;
    for (const auto& [name, count] : unsupported_)
        if (count > 1) diags_.warning({}, name + ": " + std::to_string(count) + " primitives were skipped");
    // The thread limit holds for the whole frame: rendering, the imager and the displays.
    std::unique_ptr<tbb::global_control> limit;
    if (scene_->options.threads > 0)
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      size_t(scene_->options.threads));
    Hider hider(*scene_, *shading_, diags_);
    FrameBuffer fb;
    struct Progress {
        const RenderConfig* config;
    } progress{&config_};
    auto report = [](int pct, void* user) {
        auto* p = static_cast<Progress*>(user);
        if (p->config->onProgress) p->config->onProgress(pct);
    };
    bool ok = hider.render(fb, config_.progress ? +report : nullptr, &progress);
    stats_ = std::make_unique<RenderStats>();
    const RenderStats& s = hider.stats();
    auto copy = [](std::atomic<uint64_t>& dst, const std::atomic<uint64_t>& src) { dst = src.load(); };
    copy(stats_->pieces, s.pieces), copy(stats_->splits, s.splits), copy(stats_->eyeSplits, s.eyeSplits);
    copy(stats_->grids, s.grids), copy(stats_->micropolygons, s.micropolygons);
    copy(stats_->shadedPoints, s.shadedPoints), copy(stats_->culledOffscreen, s.culledOffscreen);
    copy(stats_->culledHidden, s.culledHidden), copy(stats_->culledBackfacing, s.culledBackfacing);
    copy(stats_->samplesHit, s.samplesHit), copy(stats_->lightRuns, s.lightRuns);
    copy(stats_->shaderInstructions, s.shaderInstructions), copy(stats_->nonFinite, s.nonFinite);
    copy(stats_->proceduralsExpanded, s.proceduralsExpanded);
    stats_->surfacesConverted = surfacesConverted_, stats_->surfacesShared = surfacesShared_;
    copy(stats_->peakGridBytes, s.peakGridBytes);
    for (int p = 0; p < RenderStats::PhaseCount; ++p) copy(stats_->phaseNanos[p], s.phaseNanos[p]);
    stats_->seconds = s.seconds;
    if (s.nonFinite > 0)
        diags_.warning({}, std::to_string(s.nonFinite.load()) + " NaN or infinite shading results were set to 0");
    if (ok && scene_->options.imager) ok = applyImager(*shading_, *scene_->options.imager, fb, scene_->camera);
    std::vector<std::string> written;
    auto writeStart = std::chrono::steady_clock::now();
    if (!ok || !writeDisplays(fb, scene_->camera, scene_->options, diags_, &written)) failed_ = true;
    stats_->writeSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - writeStart).count();
    if (config_.onStats) config_.onStats(frame_->frameNumber, *stats_);
    written_.insert(written_.end(), written.begin(), written.end());
    ++worlds_;
    scene_.reset();
    instances_.clear();
    lights_.clear();
    objects_.clear();
    keepAlive_.clear();
    instanceSurfaces_.clear();
}

void ReyesBackend::textureRequest(const RiCall& call) {
    // The makers report at the file they were reading or writing; a RIB author needs the
    // request's line too, so reports move to it with the file named in the text.
    struct AtRequest : DiagnosticSink {
        DiagnosticSink& out;
        const RiCall& call;
        AtRequest(DiagnosticSink& o, const RiCall& c) : out(o), call(c) {}
        void report(const Diagnostic& d) override {
            Diagnostic at = d;
            at.message = std::string(call.name()) + ": " + (d.loc.file.empty() ? "" : d.loc.file + ": ") + d.message;
            at.loc = call.loc;
            out.report(at);
        }
    } sink(diags_, call);
    const ParamList& pl = call.params;
    if (call.id == RequestId::MakeBump || call.id == RequestId::MakeBrickMap) {
        diags_.error(call.loc, std::string(call.name()) + " is not supported yet; nothing was made");
        failed_ = true;
        return;
    }
    ImageModule* module = imageModule(sink);
    if (!module) {
        failed_ = true;
        return;
    }
    std::string output;
    bool ok = true;
    switch (call.id) {
        case RequestId::MakeTexture:
            output = call.stringArg(1);
            ok = module->riMakeTexture(call.stringArg(0), output, call.stringArg(2), call.stringArg(3),
                                       call.stringArg(4), call.floatArg(5), call.floatArg(6), pl, sink);
            break;
        case RequestId::MakeLatLongEnvironment:
            output = call.stringArg(1);
            ok = module->riMakeLatLongEnvironment(call.stringArg(0), output, call.stringArg(2), call.floatArg(3),
                                                  call.floatArg(4), pl, sink);
            break;
        case RequestId::MakeCubeFaceEnvironment:
            output = call.stringArg(6);
            ok = module->riMakeCubeFaceEnvironment({call.stringArg(0), call.stringArg(1), call.stringArg(2),
                                                    call.stringArg(3), call.stringArg(4), call.stringArg(5)},
                                                   output, call.floatArg(7), call.stringArg(8), call.floatArg(9),
                                                   call.floatArg(10), pl, sink);
            break;
        case RequestId::MakeShadow:
            output = call.stringArg(1);
            ok = module->riMakeShadow(call.stringArg(0), output, pl, sink);
            break;
        default:
            return;
    }
    if (!ok) failed_ = true;
    if (services_) services_->textures().invalidate(output);
}

void ReyesBackend::worldAbandoned() {
    scene_.reset();
    failed_ = true;
}

}  // namespace ribbon
