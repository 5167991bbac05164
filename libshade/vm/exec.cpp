// The interpreter: register binding, structured control flow under run-state masks,
// the lazy light cache, and the non-finite value policy.
#include "libshade/vm/vm_pvt.h"

#include <algorithm>
#include <cstring>

namespace ribbon {

using namespace vm;

// MaskStack ----------------------------------------------------------------------------

void MaskStack::reset(int n) {
    n_ = n;
    top_ = 0;
    if (buf_.size() < size_t(n) * 8) buf_.resize(size_t(n) * 8);
    if (counts_.size() < 8) counts_.resize(8);
    std::memset(buf_.data(), 1, size_t(n));
    counts_[0] = n;
}

int MaskStack::push() {
    size_t need = size_t(top_ + 2) * size_t(n_);
    if (buf_.size() < need) buf_.resize(std::max(need, buf_.size() * 2));
    if (counts_.size() < size_t(top_ + 2)) counts_.resize(size_t(top_ + 2) * 2);
    std::memcpy(at(top_ + 1), at(top_), size_t(n_));
    counts_[size_t(top_ + 1)] = counts_[size_t(top_)];
    return ++top_;
}

void MaskStack::recount(int level) {
    const uint8_t* m = at(level);
    int c = 0;
    for (int i = 0; i < n_; ++i) c += m[i];
    counts_[size_t(level)] = c;
}

void MaskStack::clearActiveFrom(int from) {
    const uint8_t* cur = at(top_);
    for (int level = from; level < top_; ++level) {
        uint8_t* m = at(level);
        for (int i = 0; i < n_; ++i) m[i] &= uint8_t(!cur[i]);
        recount(level);
    }
    std::memset(at(top_), 0, size_t(n_));
    counts_[size_t(top_)] = 0;
}

// Arena --------------------------------------------------------------------------------

void* Arena::raw(size_t bytes, size_t align) {
    while (current_ < blocks_.size()) {
        Block& b = blocks_[current_];
        size_t start = (b.used + align - 1) & ~(align - 1);
        if (start + bytes <= b.size) {
            b.used = start + bytes;
            return b.data.get() + start;
        }
        ++current_;
    }
    size_t size = std::max<size_t>(bytes + align, size_t(1) << 20);
    Block b;
    b.data.reset(new unsigned char[size]);
    b.size = size;
    blocks_.push_back(std::move(b));
    current_ = blocks_.size() - 1;
    return raw(bytes, align);
}

float* Arena::floats(size_t n) { return static_cast<float*>(raw(std::max<size_t>(n, 1) * sizeof(float), 64)); }

float* Arena::zeroFloats(size_t n) {
    float* f = floats(n);
    std::memset(f, 0, n * sizeof(float));
    return f;
}

Symbol* Arena::symbols(size_t n) {
    Symbol* s = static_cast<Symbol*>(raw(std::max<size_t>(n, 1) * sizeof(Symbol), alignof(Symbol)));
    for (size_t i = 0; i < n; ++i) new (s + i) Symbol();
    return s;
}

uint8_t* Arena::bytes(size_t n) { return static_cast<uint8_t*>(raw(std::max<size_t>(n, 1), 64)); }

void Arena::reset() {
    for (auto& b : blocks_) b.used = 0;
    current_ = 0;
}

BatchState::~BatchState() = default;

// ShadingContext -------------------------------------------------------------------------

ShadingContext::ShadingContext(ShadingSystem& system) : system_(system), batch_(new BatchState(*this)) {}
ShadingContext::~ShadingContext() = default;

void ShadingContext::beginBatch(ShadingPoints& points) {
    batch_->layers.clear();
    batch_->lights.clear();
    batch_->arena.reset();
    batch_->points = &points;
    batch_->lights.reserve(points.lights.size());
    for (const auto& l : points.lights) {
        if (!l.shader) continue;
        LightEval e;
        e.light = l.shader;
        e.ambient = l.shader->shader().isAmbientLight();
        batch_->lights.push_back(std::move(e));
    }
    ++stats_.batches;
}

bool ShadingContext::run(const ShaderInstance& instance) {
    ShadingPoints& pts = *batch_->points;
    auto exec = std::make_unique<Exec>(*this, *batch_, instance, pts);
    bool ok = exec->run();
    stats_.pointsShaded += uint64_t(pts.count);
    stats_.instructions += exec->instructions_;
    batch_->layers.emplace_back(&instance, std::move(exec));
    return ok;
}

const float* ShadingContext::output(const ShaderInstance& instance, const std::string& name, bool* varying,
                                    TypeSpec* type) const {
    for (auto it = batch_->layers.rbegin(); it != batch_->layers.rend(); ++it) {
        if (it->first != &instance) continue;
        int idx = it->second->findSymbol(name);
        if (idx < 0) return nullptr;
        const Reg& r = it->second->regOfSymbol(idx);
        if (varying) *varying = r.varying();
        if (type) *type = instance.shader().object().symbols[size_t(idx)].type;
        return r.f;
    }
    return nullptr;
}

void ShadingContext::endBatch() {
    if (pluginThread_) vm::endPluginBatch(*this);
    batch_->layers.clear();
    batch_->lights.clear();
    batch_->points = nullptr;
}

// Exec -----------------------------------------------------------------------------------

Exec::Exec(ShadingContext& ctx, BatchState& batch, const ShaderInstance& inst, ShadingPoints& pts)
    : ctx_(ctx), batch_(batch), inst_(inst), pts_(pts), n_(std::max(pts.count, 1)) {}

Exec::~Exec() = default;

ShadingSystem& Exec::system() { return ctx_.system_; }
RendererServices& Exec::services() { return ctx_.system_.services(); }

void Exec::warning(const Instr& in, const std::string& msg) {
    const auto& files = shader().object().files;
    SourceLoc loc{in.file < int(files.size()) ? files[size_t(in.file)] : shader().path(), in.line, 0};
    system().diagnostics().warning(loc, "shader '" + shader().name() + "': " + msg);
}

void Exec::error(const Instr& in, const std::string& msg) {
    const auto& files = shader().object().files;
    SourceLoc loc{in.file < int(files.size()) ? files[size_t(in.file)] : shader().path(), in.line, 0};
    system().diagnostics().error(loc, "shader '" + shader().name() + "': " + msg);
    stopped_ = true;
}

uint64_t Exec::randomSeed(const Instr& in) {
    uint32_t& count = executions_[size_t(in.index)];
    return hash64(pts_.seed ^ hash64((uint64_t(in.index) << 32) ^ count++));
}

void Exec::derivatives(const Reg& r, int k, float* du, float* dv) {
    if (!r.varying() || !pts_.topology) {
        if (du) std::fill(du, du + n_, 0.0f);
        if (dv) std::fill(dv, dv + n_, 0.0f);
        return;
    }
    pts_.topology->derivatives(r.comp(k), du, dv);
}

static void fillDefaults(Reg& r, int n, const std::vector<float>& floats, const std::vector<Symbol>& strings) {
    // Copies `elems` values into a register (broadcast to every point when varying).
    int points = r.varying() ? n : 1;
    for (int e = 0; e < r.elems && r.f; ++e)
        for (int k = 0; k < r.comps; ++k) {
            size_t src = size_t(e) * size_t(r.comps) + size_t(k);
            float v = src < floats.size() ? floats[src] : 0.0f;
            float* c = r.element(e).comp(k);
            for (int i = 0; i < points; ++i) c[i] = v;
        }
    if (r.s)
        for (int e = 0; e < r.elems; ++e) {
            Symbol v = size_t(e) < strings.size() ? strings[size_t(e)] : Symbol();
            Symbol* c = r.element(e).s;
            for (int i = 0; i < points; ++i) c[i] = v;
        }
}

static Reg allocate(Arena& a, const TypeSpec& t, bool varying, int n, int elems, bool zero) {
    Reg r;
    r.type = t.type;
    r.comps = std::max(floatsPerValue(t.type), 1);
    r.elems = std::max(elems, 0);
    r.cs = varying ? n : 1;
    r.ps = varying ? 1 : 0;
    size_t points = varying ? size_t(n) : 1;
    if (t.type == TypeCode::String) {
        r.comps = 1;
        r.s = a.symbols(size_t(r.elems) * points);
    } else {
        size_t count = size_t(r.comps) * size_t(r.elems) * points;
        r.f = zero ? a.zeroFloats(count) : a.floats(count);
    }
    return r;
}

bool Exec::bind() {
    const ShaderObject& obj = shader().object();
    Arena& arena = batch_.arena;
    regs_.resize(obj.symbols.size());
    executions_.assign(obj.code.size(), 0);
    for (size_t i = 0; i < obj.symbols.size(); ++i) {
        const SloSymbol& s = obj.symbols[i];
        bool varying = s.storage == StorageClass::Varying;
        int elems = s.type.arrayLength > 0 ? s.type.arrayLength : 1;
        Reg& r = regs_[i];
        switch (s.kind) {
            case SymbolKind::Const: {
                elems = s.type.type == TypeCode::String ? int(s.strings.size())
                                                        : int(s.floats.size()) / std::max(floatsPerValue(s.type.type), 1);
                if (s.type.arrayLength == 0) elems = 1;
                r = allocate(arena, s.type, false, n_, elems, false);
                std::vector<Symbol> strs;
                for (const auto& x : s.strings) strs.push_back(Symbol(x));
                fillDefaults(r, n_, s.floats, strs);
                break;
            }
            case SymbolKind::Global: {
                int gi = shader().globalOf(int(i));
                if (gi < 0) {
                    r = allocate(arena, s.type, varying, n_, elems, true);
                    break;
                }
                Global g = Global(gi);
                GlobalSlot& slot = pts_.global(g);
                if (slot.data && slot.varying == varying && s.type.type == globalType(g)) {
                    r.type = s.type.type;
                    r.comps = std::max(floatsPerValue(r.type), 1);
                    r.f = slot.data;
                    r.cs = varying ? n_ : 1;
                    r.ps = varying ? 1 : 0;
                    break;
                }
                r = allocate(arena, s.type, varying, n_, 1, true);
                if (slot.data) {
                    // Class differs: broadcast a uniform slot, or take the first value of a varying one.
                    for (int k = 0; k < r.comps; ++k) {
                        float* dst = r.comp(k);
                        const float* src = slot.data + size_t(k) * size_t(slot.varying ? n_ : 1);
                        if (varying)
                            for (int p = 0; p < n_; ++p) dst[p] = slot.varying ? src[p] : src[0];
                        else
                            dst[0] = src[0];
                    }
                } else if (g == Global::ncomps) {
                    fillDefaults(r, n_, {3.0f}, {});
                } else if (g == Global::Cs || g == Global::Os || g == Global::alpha) {
                    fillDefaults(r, n_, {1.0f, 1.0f, 1.0f}, {});
                }
                break;
            }
            case SymbolKind::Param:
            case SymbolKind::OutputParam: {
                const ShaderInstance::Value& v = inst_.values()[i];
                if (s.type.arrayLength < 0) elems = v.elements;
                // A primitive variable of the same name and type overrides the value.
                const PrimVarBinding* pv = nullptr;
                Symbol name = shader().nameOf(int(i));
                for (const auto& b : pts_.primvars)
                    if (b.name == name && b.type.type == s.type.type &&
                        (b.type.arrayLength == s.type.arrayLength || s.type.arrayLength < 0) &&
                        (!b.varying || varying)) {
                        pv = &b;
                        break;
                    }
                r = allocate(arena, s.type, varying, n_, elems, false);
                if (pv) {
                    if (pv->type.arrayLength > 0 && s.type.arrayLength < 0) {
                        r = allocate(arena, pv->type, varying, n_, pv->type.arrayLength, false);
                    }
                    if (r.s) {
                        std::vector<Symbol> strs(pv->strings, pv->strings + r.elems);
                        fillDefaults(r, n_, {}, strs);
                    } else {
                        size_t count = size_t(r.comps) * size_t(r.elems);
                        if (pv->varying) {
                            std::memcpy(r.f, pv->floats, count * size_t(n_) * sizeof(float));
                        } else {
                            std::vector<float> vals(pv->floats, pv->floats + count);
                            fillDefaults(r, n_, vals, {});
                        }
                    }
                } else {
                    fillDefaults(r, n_, v.floats, v.strings);
                }
                break;
            }
            case SymbolKind::Local:
                // Zeroed unless the code surely writes it before reading it.
                r = allocate(arena, s.type, varying, n_, elems, !shader().assignedFirst(int(i)));
                break;
            case SymbolKind::Temp:
                r = allocate(arena, s.type, varying, n_, elems, s.type.type == TypeCode::String);
                break;
        }
    }
    return true;
}

bool Exec::run() {
    const ShaderObject& obj = shader().object();
    masks_.reset(n_);
    if (pts_.count <= 0) return true;
    if (!bind()) return false;
    debugNonFinite_ = shader().debugNonFinite_.load(std::memory_order_relaxed);
    // Parameters whose defaults are computed, in declaration order, unless the request or
    // a primitive variable gave them.
    for (size_t i = 0; i < obj.symbols.size() && !stopped_; ++i) {
        const SloSymbol& s = obj.symbols[i];
        if (s.initBegin < 0 || inst_.values()[i].overridden) continue;
        bool fromPrimvar = false;
        Symbol name = shader().nameOf(int(i));
        for (const auto& b : pts_.primvars)
            if (b.name == name) fromPrimvar = true;
        if (!fromPrimvar) runRange(s.initBegin, s.initEnd);
    }
    if (!stopped_) runRange(obj.mainBegin, int(obj.code.size()));
    checkNonFinite();
    copyOutGlobals();
    return !stopped_;
}

void Exec::copyOutGlobals() {
    // Globals that could not be bound in place (no buffer of the right class) are copied
    // back to the batch's buffer if it has one, so writes to Ci, Oi, P, N, L, Cl... arrive.
    const ShaderObject& obj = shader().object();
    for (size_t i = 0; i < obj.symbols.size(); ++i) {
        const SloSymbol& s = obj.symbols[i];
        int gi = shader().globalOf(int(i));
        if (gi < 0) continue;
        Global g = Global(gi);
        GlobalSlot& slot = pts_.global(g);
        const Reg& r = regs_[i];
        if (!slot.data || !slot.varying || !r.f || r.f == slot.data || s.type.type != globalType(g)) continue;
        for (int k = 0; k < r.comps; ++k) {
            float* dst = slot.data + size_t(k) * size_t(n_);
            const float* src = r.comp(k);
            for (int p = 0; p < n_; ++p) dst[p] = src[p * r.ps];
        }
    }
}

bool Exec::runRange(int begin, int end) {
    const auto& code = shader().code().instrs;
    for (int pc = begin; pc < end && !stopped_;) {
        if (masks_.currentCount() == 0) return true;
        const Instr& in = code[size_t(pc)];
        ++instructions_;
        switch (in.kind) {
            case InstrKind::Call:
                in.fn(*this, in);
                if (debugNonFinite_) checkInstruction(in);
                ++pc;
                break;
            case InstrKind::If:
                execIf(in);
                pc = in.jump[1];
                break;
            case InstrKind::Loop:
                execLoop(in);
                pc = in.jump[2];
                break;
            case InstrKind::Block:
                execBlock(in);
                pc = in.jump[0];
                break;
            case InstrKind::Illuminance:
                execIlluminance(in);
                pc = in.jump[0];
                break;
            case InstrKind::Illuminate:
            case InstrKind::Solar:
                execIlluminate(in, in.kind == InstrKind::Solar);
                pc = in.jump[0];
                break;
            case InstrKind::Break:
            case InstrKind::Continue:
            case InstrKind::Return: {
                // Leave the target construct for the active points.
                int depth = in.kind == InstrKind::Return ? 1 : in.imm;
                int target = -1;
                for (int f = int(frames_.size()) - 1; f >= 0; --f) {
                    bool isLoop = frames_[size_t(f)].loop;
                    if ((in.kind == InstrKind::Return) != isLoop && --depth == 0) {
                        target = f;
                        break;
                    }
                }
                if (target < 0) {
                    // A return outside any function body ends the shader for these points.
                    if (in.kind == InstrKind::Return) masks_.clearActiveFrom(0);
                    else error(in, std::string(in.name) + " outside a loop");
                    return !stopped_;
                }
                const Frame& fr = frames_[size_t(target)];
                masks_.clearActiveFrom(in.kind == InstrKind::Continue ? fr.iterLevel : fr.level);
                ++pc;
                break;
            }
        }
    }
    return !stopped_;
}

void Exec::execIf(const Instr& in) {
    int thenBegin = in.index + 1, elseBegin = in.jump[0], end = in.jump[1];
    if (in.imm < 0) {   // a gather before ray tracing: every ray misses
        runRange(elseBegin, end);
        return;
    }
    const Reg& c = reg(in, 0);
    if (!c.varying()) {
        if (c.f[0] != 0.0f) runRange(thenBegin, elseBegin);
        else runRange(elseBegin, end);
        return;
    }
    // Both masks are made before either branch runs, so a branch that writes the
    // condition's register cannot change which points take the other one.
    int elseLevel = masks_.push();
    uint8_t* em = masks_.at(elseLevel);
    for (int i = 0; i < n_; ++i) em[i] &= uint8_t(c.f[i] == 0.0f);
    masks_.recount(elseLevel);
    int thenLevel = masks_.push();
    uint8_t* tm = masks_.at(thenLevel);
    const uint8_t* parent = masks_.at(elseLevel - 1);
    for (int i = 0; i < n_; ++i) tm[i] = uint8_t(parent[i] && c.f[i] != 0.0f);
    masks_.recount(thenLevel);
    if (masks_.count(thenLevel)) runRange(thenBegin, elseBegin);
    masks_.pop();
    if (masks_.count(elseLevel) && elseBegin < end) runRange(elseBegin, end);
    masks_.pop();
}

void Exec::execLoop(const Instr& in) {
    int condBegin = in.index + 1, body = in.jump[0], step = in.jump[1], end = in.jump[2];
    int loopLevel = masks_.push();
    frames_.push_back({true, loopLevel, loopLevel});
    long limit = system().loopLimit();
    long iterations = 0;
    while (!stopped_) {
        runRange(condBegin, body);
        if (stopped_) break;
        const Reg& c = reg(in, 0);
        uint8_t* lm = masks_.at(loopLevel);
        if (c.varying()) {
            for (int i = 0; i < n_; ++i) lm[i] &= uint8_t(c.f[i] != 0.0f);
            masks_.recount(loopLevel);
        } else if (c.f[0] == 0.0f) {
            break;
        }
        if (masks_.count(loopLevel) == 0) break;
        if (++iterations > limit) {
            error(in, "a loop ran more than " + std::to_string(limit) +
                          " times and was stopped (Option \"limits\" \"shaderloops\")");
            break;
        }
        int iterLevel = masks_.push();
        frames_.back().iterLevel = iterLevel;
        runRange(body, step);
        masks_.pop();
        if (stopped_ || masks_.count(loopLevel) == 0) break;
        runRange(step, end);
    }
    frames_.pop_back();
    masks_.pop();
}

void Exec::execBlock(const Instr& in) {
    int level = masks_.push();
    frames_.push_back({false, level, level});
    runRange(in.index + 1, in.jump[0]);
    frames_.pop_back();
    masks_.pop();
}

void Exec::checkInstruction(const Instr& in) {
    // Debug mode for non-finite values: report the first instruction that turns finite
    // inputs into a non-finite result.
    if (in.nargs == 0) return;
    const Reg& d = reg(in, 0);
    if (!d.f) return;
    auto nonFinite = [&](const Reg& r, int i) {
        for (int e = 0; e < r.elems; ++e)
            for (int k = 0; k < r.comps; ++k)
                if (!std::isfinite(r.element(e).at(k, i))) return true;
        return false;
    };
    int bad = 0;
    forActive([&](int i) {
        if (!nonFinite(d, d.varying() ? i : 0)) return;
        for (int a = 1; a < in.nargs; ++a) {
            const Reg& x = reg(in, a);
            if (x.f && nonFinite(x, x.varying() ? i : 0)) return;
        }
        ++bad;
    });
    if (bad) warning(in, std::string(in.name) + "() produced a NaN or infinite value (" + std::to_string(bad) +
                             " points)");
}

void Exec::checkNonFinite() {
    // Outputs that leave the shader: written globals and output parameters. Non-finite
    // values become 0 and are counted; the shader is switched to per-instruction
    // checking so that later batches name the line that produced them.
    const ShaderObject& obj = shader().object();
    int count = 0;
    std::string where;
    for (int i : shader().writtenOutputs_) {
        const Reg& r = regs_[size_t(i)];
        if (!r.f) continue;
        size_t total = size_t(r.comps) * size_t(r.elems) * size_t(r.varying() ? n_ : 1);
        // A branch-free scan of the exponent bits (all ones = NaN or infinity).
        uint32_t bad = 0;
        const uint32_t* bits = reinterpret_cast<const uint32_t*>(r.f);
        for (size_t k = 0; k < total; ++k) bad |= uint32_t((bits[k] & 0x7f800000u) == 0x7f800000u);
        if (!bad) continue;
        int here = 0;
        for (size_t k = 0; k < total; ++k)
            if (!std::isfinite(r.f[k])) {
                r.f[k] = 0.0f;
                ++here;
            }
        count += here;
        where += (where.empty() ? "" : ", ") + obj.symbols[size_t(i)].name;
    }
    if (!count) return;
    ctx_.stats_.nonFinite += uint64_t(count);
    if (!shader().debugNonFinite_.exchange(true)) {
        system().diagnostics().warning({shader().path(), 0, 0},
                                       "shader '" + shader().name() + "' produced NaN or infinite values in " +
                                           where + " (set to 0); checking every instruction from now on to "
                                           "find the line");
    }
}

// Lights ---------------------------------------------------------------------------------

std::vector<LightEval*> Exec::lightsAt(const Reg& position) {
    // Each light runs once per batch and position; the results are cached.
    std::vector<LightEval*> out;
    // One copy of the position per batch: when it changes, every light is out of date.
    std::vector<float>& pos = batch_.lightPosition;
    size_t count = size_t(3) * size_t(n_);
    bool same = pos.size() == count;
    if (same && position.varying()) {
        same = std::memcmp(pos.data(), position.f, count * sizeof(float)) == 0;
    } else if (same) {
        for (int k = 0; k < 3 && same; ++k)
            for (int i = 0; i < n_ && same; ++i) same = pos[size_t(k) * size_t(n_) + size_t(i)] == position.f[k];
    }
    if (!same) {
        pos.resize(count);
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < n_; ++i) pos[size_t(k) * size_t(n_) + size_t(i)] = position.at(k, i);
        ++batch_.lightGeneration;
    }
    for (auto& le : batch_.lights) {
        if (!le.evaluated || le.generation != batch_.lightGeneration) {
            le.generation = batch_.lightGeneration;
            // The light's own batch: Ps is the surface point, P the light's origin.
            auto lp = std::make_unique<ShadingPoints>();
            lp->count = pts_.count;
            lp->objectToCurrent = pts_.objectToCurrent;
            lp->seed = pts_.seed ^ 0x6c696768u;
            lp->renderState = pts_.renderState;
            lp->global(Global::E) = pts_.global(Global::E);
            lp->global(Global::Ps) = {pos.data(), true};
            lp->global(Global::time) = pts_.global(Global::time);
            lp->global(Global::dtime) = pts_.global(Global::dtime);
            float* origin = batch_.arena.floats(3);
            Vec3 o = le.light->shaderToCurrent().transformPoint(Vec3());
            origin[0] = o.x, origin[1] = o.y, origin[2] = o.z;
            lp->global(Global::P) = {origin, false};
            float* L = batch_.arena.floats(size_t(3) * size_t(n_));   // written where the light reaches
            float* Cl = batch_.arena.zeroFloats(size_t(3) * size_t(n_));
            float* Ol = batch_.arena.floats(size_t(3) * size_t(n_));
            std::fill(Ol, Ol + size_t(3) * size_t(n_), 1.0f);
            lp->global(Global::L) = {L, true};
            lp->global(Global::Cl) = {Cl, true};
            lp->global(Global::Ol) = {Ol, true};
            lp->topology = nullptr;
            le.illuminated = batch_.arena.bytes(size_t(n_));
            std::memset(le.illuminated, le.ambient ? 1 : 0, size_t(n_));
            le.exec = std::make_unique<Exec>(ctx_, batch_, *le.light, *lp);
            le.exec->ownedPoints_ = std::move(lp);
            le.exec->lightTarget_ = &le;
            le.exec->run();
            ++ctx_.stats_.lightRuns;
            auto mkReg = [&](float* f) {
                Reg r;
                r.f = f;
                r.comps = 3;
                r.cs = n_;
                r.ps = 1;
                r.type = TypeCode::Color;
                return r;
            };
            le.L = mkReg(L);
            le.Cl = mkReg(Cl);
            le.Ol = mkReg(Ol);
            auto flag = [&](int idx, float& uniformValue, const float*& perPoint) {
                uniformValue = 0;
                perPoint = nullptr;
                if (idx < 0) return;
                const Reg& r = le.exec->regOfSymbol(idx);
                if (r.type != TypeCode::Float || !r.f) return;
                if (r.varying()) perPoint = r.f;
                else uniformValue = r.f[0];
            };
            flag(le.light->shader().special_.nondiffuse, le.nondiffuseU, le.nondiffuse);
            flag(le.light->shader().special_.nonspecular, le.nonspecularU, le.nonspecular);
            le.evaluated = true;
        }
        out.push_back(&le);
    }
    return out;
}

static bool categoryMatches(const std::vector<std::string>& cats, const std::string& expr) {
    // "" = every light; "name" = lights in category name; "-name" = not in it; "a&b",
    // "a|b" combine (| binds looser than &).
    if (expr.empty()) return true;
    auto has = [&](const std::string& c) { return std::find(cats.begin(), cats.end(), c) != cats.end(); };
    size_t bar = expr.find('|');
    if (bar != std::string::npos)
        return categoryMatches(cats, expr.substr(0, bar)) || categoryMatches(cats, expr.substr(bar + 1));
    size_t amp = expr.find('&');
    if (amp != std::string::npos)
        return categoryMatches(cats, expr.substr(0, amp)) && categoryMatches(cats, expr.substr(amp + 1));
    std::string term = expr;
    term.erase(0, term.find_first_not_of(" \t"));
    term.erase(term.find_last_not_of(" \t") + 1);
    if (!term.empty() && term[0] == '-') return !has(term.substr(1));
    return has(term);
}

void Exec::execIlluminance(const Instr& in) {
    // illuminance([category,] P [, axis, angle]) body
    int a = 0;
    std::string category;
    if (in.nargs > 0 && reg(in, 0).type == TypeCode::String) {
        category = reg(in, 0).s[0].str();
        a = 1;
    }
    if (in.nargs <= a) {
        error(in, "illuminance needs a position");
        return;
    }
    const Reg& P = reg(in, a);
    const Reg* axis = in.nargs >= a + 3 ? &reg(in, a + 1) : nullptr;
    const Reg* angle = in.nargs >= a + 3 ? &reg(in, a + 2) : nullptr;
    const auto& sp = shader().special_;
    int Li = sp.L, Cli = sp.Cl, Oli = sp.Ol;
    auto lights = lightsAt(P);
    int loopLevel = masks_.push();
    frames_.push_back({true, loopLevel, loopLevel});
    for (LightEval* le : lights) {
        if (le->ambient || !categoryMatches(le->light->categories(), category)) continue;
        if (masks_.count(loopLevel) == 0) break;
        int level = masks_.push();
        frames_.back().iterLevel = level;
        uint8_t* m = masks_.at(level);
        for (int i = 0; i < n_; ++i) {
            if (!m[i]) continue;
            if (!le->illuminated[i]) {
                m[i] = 0;
                continue;
            }
            if (axis) {
                // The light direction as seen from the surface is -L of the light.
                Vec3 l(-le->L.at(0, i), -le->L.at(1, i), -le->L.at(2, i));
                Vec3 ax(axis->at(0, i), axis->at(1, i), axis->at(2, i));
                float ll = length(l), al = length(ax);
                float cosang = (ll > 0 && al > 0) ? dot(l, ax) / (ll * al) : 1.0f;
                float ang = angle->at(0, i);
                if (ang < kPi && cosang < std::cos(ang)) m[i] = 0;
            }
        }
        masks_.recount(level);
        if (masks_.count(level)) {
            auto copy = [&](int sym, const Reg& src, float sign) {
                if (sym < 0) return;
                const Reg& dst = regs_[size_t(sym)];
                if (!dst.f || !dst.varying()) return;
                for (int k = 0; k < 3; ++k) {
                    float* d = dst.comp(k);
                    const float* s = src.comp(k);
                    forActive([&](int i) { d[i] = sign * s[i]; });
                }
            };
            copy(Li, le->L, -1.0f);
            copy(Cli, le->Cl, 1.0f);
            copy(Oli, le->Ol, 1.0f);
            currentLight_ = le;
            runRange(in.index + 1, in.jump[0]);
            currentLight_ = nullptr;
        }
        masks_.pop();
        if (stopped_) break;
    }
    frames_.pop_back();
    masks_.pop();
}

void Exec::execIlluminate(const Instr& in, bool solar) {
    // illuminate(from [, axis, angle]) / solar([axis, angle]) in a light shader: set L for
    // the points the light reaches and run the body for them.
    int Li = shader().special_.L;
    const Reg* from = (!solar && in.nargs >= 1) ? &reg(in, 0) : nullptr;
    int ax0 = solar ? 0 : 1;
    const Reg* axis = in.nargs >= ax0 + 2 ? &reg(in, ax0) : nullptr;
    const Reg* angle = in.nargs >= ax0 + 2 ? &reg(in, ax0 + 1) : nullptr;
    int psi = shader().special_.Ps;
    Reg Ps = psi >= 0 ? regs_[size_t(psi)] : Reg();
    if (!Ps.f) {
        const GlobalSlot& slot = pts_.global(Global::Ps);
        Ps.f = slot.data;
        Ps.comps = 3;
        Ps.cs = slot.varying ? n_ : 1;
        Ps.ps = slot.varying ? 1 : 0;
    }
    int level = masks_.push();
    uint8_t* m = masks_.at(level);
    Reg L = Li >= 0 ? regs_[size_t(Li)] : Reg();
    const GlobalSlot& lslot = pts_.global(Global::L);
    float* lout = (lslot.data && lslot.varying && lslot.data != L.f) ? lslot.data : nullptr;
    if (solar && (!axis || !axis->varying())) {
        // A distant light: one direction for every point.
        Vec3 l = axis ? Vec3(axis->f[0], axis->f[axis->cs], axis->f[2 * axis->cs]) : Vec3();
        float* outs[2] = {(L.f && L.varying()) ? L.f : nullptr, lout};
        for (float* o : outs) {
            if (!o) continue;
            for (int i = 0; i < n_; ++i)
                if (m[i]) {
                    o[i] = l.x;
                    o[size_t(n_) + size_t(i)] = l.y;
                    o[2 * size_t(n_) + size_t(i)] = l.z;
                }
        }
    }
    for (int i = 0; i < n_ && !(solar && (!axis || !axis->varying())); ++i) {
        if (!m[i]) continue;
        Vec3 l;
        if (solar) {
            l = axis ? Vec3(axis->at(0, i), axis->at(1, i), axis->at(2, i)) : Vec3();
        } else if (Ps.f && from) {
            l = Vec3(Ps.at(0, i) - from->at(0, i), Ps.at(1, i) - from->at(1, i), Ps.at(2, i) - from->at(2, i));
            if (axis) {
                Vec3 ax(axis->at(0, i), axis->at(1, i), axis->at(2, i));
                float ll = length(l), al = length(ax);
                float cosang = (ll > 0 && al > 0) ? dot(l, ax) / (ll * al) : 1.0f;
                float ang = angle->at(0, i);
                if (ang < kPi && cosang < std::cos(ang)) {
                    m[i] = 0;
                    continue;
                }
            }
        }
        if (L.f && L.varying()) {
            L.at(0, i) = l.x;
            L.at(1, i) = l.y;
            L.at(2, i) = l.z;
        }
        if (lout) {
            lout[i] = l.x;
            lout[size_t(n_) + size_t(i)] = l.y;
            lout[2 * size_t(n_) + size_t(i)] = l.z;
        }
    }
    masks_.recount(level);
    if (lightTarget_ && lightTarget_->illuminated) {
        const uint8_t* mm = masks_.at(level);
        for (int i = 0; i < n_; ++i)
            if (mm[i]) lightTarget_->illuminated[i] = 1;
    }
    if (masks_.count(level)) runRange(in.index + 1, in.jump[0]);
    masks_.pop();
}

}  // namespace ribbon
