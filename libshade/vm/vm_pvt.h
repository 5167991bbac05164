// Internals of the VM shared by the interpreter (exec.cpp) and the op implementations
// (ops_*.cpp). Not part of the shading system's interface.
#pragma once

#include "libshade/vm/shading_system.h"

#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace ribbon::vm {

class Exec;
struct Instr;

// An op implementation: reads and writes the registers named by the instruction's
// operands for the active points of the batch.
using OpFn = void (*)(Exec& ex, const Instr& in);

enum class InstrKind : uint8_t {
    Call, If, Loop, Break, Continue, Block, Return, Illuminance, Illuminate, Solar
};

struct Instr {
    InstrKind kind = InstrKind::Call;
    OpFn fn = nullptr;
    const int* args = nullptr;   // symbol indices (points into BoundCode::args)
    int nargs = 0;
    int fixed = 0;               // operands before the optional list
    int jump[3] = {-1, -1, -1};
    int file = 0, line = 0;
    int index = 0;               // position in the code
    int imm = 0;                 // op-specific constant fixed at bind time (break depth, ...)
    const char* name = "";       // op name, for messages
    const void* data = nullptr;  // op-specific data fixed at bind time (plugin calls)
};

struct BoundCode {
    std::vector<Instr> instrs;
    std::vector<int> args;
    std::vector<std::shared_ptr<const void>> keep;   // what Instr::data points to
};

// A register: the storage of one symbol for one run. Component k of element e of point
// i is f[(e * comps + k) * cs + i * ps]: cs is the batch size for varying registers and 1
// for uniform ones, ps is 1 or 0.
struct Reg {
    float* f = nullptr;
    Symbol* s = nullptr;   // strings
    int cs = 1;
    int ps = 0;
    int comps = 1;
    int elems = 1;
    TypeCode type = TypeCode::Float;

    bool varying() const { return ps != 0; }
    float* comp(int k) const { return f + size_t(k) * size_t(cs); }
    float& at(int k, int i) const { return f[size_t(k) * size_t(cs) + size_t(i) * size_t(ps)]; }
    Symbol& str(int i) const { return s[size_t(i) * size_t(ps)]; }
    Reg element(int e) const {
        Reg r = *this;
        r.elems = 1;
        if (f) r.f = f + size_t(e) * size_t(comps) * size_t(cs);
        if (s) r.s = s + size_t(e) * size_t(cs);
        return r;
    }
};

// Binding: the operand types of an instruction, for choosing an implementation.
struct BindInfo {
    const ShaderObject& shader;
    const SloOp& op;
    const SloSymbol& arg(int i) const { return shader.symbols[size_t(op.args[size_t(i)])]; }
    TypeCode type(int i) const { return arg(i).type.type; }
    bool isArray(int i) const { return arg(i).type.isArray(); }
    bool isVarying(int i) const { return arg(i).storage == StorageClass::Varying; }
    int nargs() const { return int(op.args.size()); }
    int fixed() const { return op.fixedArgs; }
};

// A binder returns the implementation for the operand types, or null with `why` set.
using Binder = OpFn (*)(const BindInfo& b, std::string& why);

class OpRegistry {
public:
    static const OpRegistry& instance();

    // An op whose binder inspects the operand types itself.
    void addBinder(const std::string& name, Binder binder);
    // A built-in with a fixed signature: result type ("void" for none) and argument
    // types separated by spaces ("point float"; "float[]" = array of any length).
    void add(const std::string& name, const char* returns, const char* args, OpFn fn);

    // The implementation for an instruction, or null with the reason.
    OpFn bind(const BindInfo& b, std::string& why) const;
    bool knows(const std::string& name) const;

private:
    struct Typed {
        bool hasResult;
        TypeSpec result;
        std::vector<TypeSpec> args;
        OpFn fn;
    };
    std::unordered_map<std::string, std::vector<Binder>> binders_;
    std::unordered_map<std::string, std::vector<Typed>> typed_;
};

// Registration functions, one per category file.
void registerCoreOps(OpRegistry& r);
void registerMathOps(OpRegistry& r);
void registerNoiseOps(OpRegistry& r);
// Whether the batched noise may use its AVX-512 form where the processor has it (the
// default); tests turn it off to check the portable form on the same machine.
void allowVectorNoise(bool allow);
void registerGeomOps(OpRegistry& r);
void registerColorOps(OpRegistry& r);
void registerMatrixOps(OpRegistry& r);
void registerStringOps(OpRegistry& r);
void registerDerivOps(OpRegistry& r);
void registerIllumOps(OpRegistry& r);
void registerTextureOps(OpRegistry& r);
void registerMessageOps(OpRegistry& r);

// Plugin calls (ops_plugin.cpp): ops named "plugin:<plugin>:<function>" (RslPlugin.h)
// or "shadeop:<function>" (shadeop.h). bindPluginOp loads the library from `dirs`, picks
// the function whose prototype matches the operand types and sets in.fn and in.data.
bool isPluginOp(const std::string& op);
bool bindPluginOp(ShadingSystem& system, const ShaderObject& shader, const SloOp& op,
                  const std::vector<std::string>& dirs, Instr& in, BoundCode& code, std::string& why);
std::shared_ptr<PluginHost> makePluginHost(ShadingSystem& system);
// The end of a batch clears the plugins' local storage of the context's thread.
void endPluginBatch(ShadingContext& context);

// A stack of run-state masks over the batch's points.
class MaskStack {
public:
    void reset(int n);
    int top() const { return top_; }
    uint8_t* at(int level) { return buf_.data() + size_t(level) * size_t(n_); }
    const uint8_t* current() const { return buf_.data() + size_t(top_) * size_t(n_); }
    int count(int level) const { return counts_[size_t(level)]; }
    int currentCount() const { return counts_[size_t(top_)]; }
    bool allOn() const { return counts_[size_t(top_)] == n_; }
    // Pushes a copy of the current mask; returns its level.
    int push();
    void pop() { --top_; }
    void recount(int level);
    // Clears the currently active points from the masks of levels [from, top].
    void clearActiveFrom(int from);

private:
    int n_ = 0;
    int top_ = 0;
    std::vector<uint8_t> buf_;
    std::vector<int> counts_;
};

// A bump allocator for one batch's registers.
class Arena {
public:
    float* floats(size_t n);                 // uninitialised
    float* zeroFloats(size_t n);
    Symbol* symbols(size_t n);               // default (empty) symbols
    uint8_t* bytes(size_t n);
    void reset();

private:
    struct Block {
        std::unique_ptr<unsigned char[]> data;
        size_t size = 0, used = 0;
    };
    void* raw(size_t bytes, size_t align);
    std::vector<Block> blocks_;
    size_t current_ = 0;
};

// The cached result of one light over the batch.
struct LightEval {
    const ShaderInstance* light = nullptr;
    std::unique_ptr<Exec> exec;
    bool ambient = false;
    bool evaluated = false;
    int generation = -1;           // the BatchState position it was evaluated at
    uint8_t* illuminated = nullptr;
    Reg L, Cl, Ol;                 // registers of the light's run
    float nondiffuseU = 0, nonspecularU = 0;
    const float* nondiffuse = nullptr;   // per point (varying) or null
    const float* nonspecular = nullptr;
};

// State of one batch: the layers run so far, the light cache, the arena.
class BatchState {
public:
    ShadingContext& context;
    ShadingPoints* points = nullptr;
    Arena arena;
    std::vector<std::pair<const ShaderInstance*, std::unique_ptr<Exec>>> layers;
    std::vector<LightEval> lights;
    // The position the lights were last evaluated at (3 x n), and a counter that changes
    // whenever it does: a light is current when its generation matches.
    std::vector<float> lightPosition;
    int lightGeneration = 0;
    explicit BatchState(ShadingContext& c) : context(c) {}
    ~BatchState();
};

// One run of one shader instance over a batch.
class Exec {
public:
    Exec(ShadingContext& ctx, BatchState& batch, const ShaderInstance& inst, ShadingPoints& pts);
    ~Exec();

    // Binds the registers, runs the parameter initialisation and the body.
    bool run();

    int n() const { return n_; }
    ShadingPoints& points() { return pts_; }
    const ShaderInstance& instance() const { return inst_; }
    const LoadedShader& shader() const { return inst_.shader(); }
    ShadingSystem& system();
    RendererServices& services();
    BatchState& batch() { return batch_; }
    Arena& arena() { return batch_.arena; }

    const Reg& reg(const Instr& in, int i) const { return regs_[size_t(in.args[i])]; }
    const Reg& regOfSymbol(int sym) const { return regs_[size_t(sym)]; }
    int findSymbol(const std::string& name) const { return shader().object().findSymbol(name); }
    const SloSymbol& symbol(const Instr& in, int i) const {
        return shader().object().symbols[size_t(in.args[i])];
    }

    // The active points of the current mask.
    const uint8_t* mask() const { return masks_.current(); }
    bool allOn() const { return masks_.allOn(); }
    int activeCount() const { return masks_.currentCount(); }
    template <class F> void forActive(F&& f) const {
        const uint8_t* m = masks_.current();
        if (masks_.allOn()) {
            for (int i = 0; i < n_; ++i) f(i);
        } else {
            for (int i = 0; i < n_; ++i)
                if (m[i]) f(i);
        }
    }
    // Calls f(i) for each active point, or once with i = 0 for a uniform destination.
    template <class F> void each(const Reg& d, F&& f) const {
        if (d.varying()) forActive(f);
        else f(0);
    }

    // A run-time problem at the instruction's source line (collapsed with a count).
    void warning(const Instr& in, const std::string& msg);
    void error(const Instr& in, const std::string& msg);   // also stops the run
    uint64_t randomSeed(const Instr& in);                    // per call site and execution

    // Lights (ops_illum.cpp and the illuminance statement).
    std::vector<LightEval*> lightsAt(const Reg& position);
    LightEval* currentLight() const { return currentLight_; }

    MaskStack& masks() { return masks_; }

    // Scratch space for one op (reused by the next op: ask once for all you need).
    float* scratch(size_t n) {
        if (scratch_.size() < n) scratch_.resize(n);
        return scratch_.data();
    }
    // d/du and d/dv of component k of a register at every point (zeros for a uniform
    // register or a batch without topology). `du`/`dv` may be null.
    void derivatives(const Reg& r, int k, float* du, float* dv);

private:
    friend class ribbon::ShadingContext;
    bool bind();
    bool runRange(int begin, int end);
    void execIf(const Instr& in);
    void execLoop(const Instr& in);
    void execBlock(const Instr& in);
    void execIlluminance(const Instr& in);
    void execIlluminate(const Instr& in, bool solar);
    void checkInstruction(const Instr& in);
    void checkNonFinite();
    void copyOutGlobals();

    struct Frame {
        bool loop;
        int level;       // loop: the mask of points still looping; block: the entry mask
        int iterLevel;   // loop: the mask of the current iteration
    };

    ShadingContext& ctx_;
    BatchState& batch_;
    const ShaderInstance& inst_;
    ShadingPoints& pts_;
    int n_;
    std::vector<Reg> regs_;
    MaskStack masks_;
    std::vector<Frame> frames_;
    std::vector<uint32_t> executions_;   // per instruction, for random()
    LightEval* currentLight_ = nullptr;
    LightEval* lightTarget_ = nullptr;                // a light run: where it records the lit points
    std::unique_ptr<ShadingPoints> ownedPoints_;      // a light run owns its batch description
    std::vector<float> scratch_;
    bool stopped_ = false;
    bool debugNonFinite_ = false;
    uint64_t instructions_ = 0;
};

// Helpers for op implementations ------------------------------------------------------

// Component c of a value of `comps` floats, from a register whose value may be a float
// broadcast to every component.
inline const float* compOf(const Reg& r, int k) { return r.comps == 1 ? r.f : r.comp(k); }

inline Vec3 v3(const Reg& r, int i) { return {r.at(0, i), r.at(1, i), r.at(2, i)}; }
inline void store3(const Reg& r, int i, const Vec3& v) {
    r.at(0, i) = v.x;
    r.at(1, i) = v.y;
    r.at(2, i) = v.z;
}

// The matrix from a named space to current space: "current", "object", "shader" or a
// space the renderer knows. False (identity) for an unknown name.
bool spaceToCurrent(Exec& ex, Symbol space, Matrix4& out);

// Writes a value the renderer supplied (attribute, option, textureinfo...) into an output
// operand of a matching type; false (operand untouched) if the types do not fit.
bool copyParam(Exec& ex, const Reg& dst, const SloSymbol& dsym, const Param& p);

// RSL's safe arithmetic: division by zero gives 0 (documented in docs/rsl.md).
inline float safeDiv(float a, float b) { return b != 0.0f ? a / b : 0.0f; }

using ribbon::hash64;       // libshade/base/math.h
using ribbon::hashToUnit;

}  // namespace ribbon::vm
