# libshade: the shading system (RSL compiler, .slo, VM, plugin loading) and the base
# utilities every layer uses (libshade/base). It knows nothing of geometry or RIB.
ribbon_add_library(ribbon_shade LAYER libshade FORBID libgeom libri
  SOURCES
    base/diagnostics.cpp
    base/math.cpp
    base/params.cpp
    base/symbol.cpp
    base/basis.cpp
    builtins.cpp
    plugin/plugin.cpp
    compiler/compiler.cpp
    compiler/const_eval.cpp
    compiler/emit.cpp
    compiler/lexer.cpp
    compiler/lower.cpp
    compiler/optimize.cpp
    compiler/parser.cpp
    compiler/preprocess.cpp
    compiler/sema.cpp
    compiler/storage.cpp
    compiler/types.cpp
    slo/shader_object.cpp
    slo/slo_info.cpp
    vm/exec.cpp
    vm/ops_color.cpp
    vm/ops_core.cpp
    vm/ops_deriv.cpp
    vm/ops_geom.cpp
    vm/ops_illum.cpp
    vm/ops_math.cpp
    vm/ops_matrix.cpp
    vm/ops_message.cpp
    vm/ops_noise.cpp
    vm/ops_plugin.cpp
    vm/ops_string.cpp
    vm/ops_texture.cpp
    vm/shading.cpp
    vm/shading_system.cpp)
# The noise has an AVX-512 form beside the portable one and both must give the same bits:
# GCC fuses a * b + c into one FMA where the target has it (C++ is not ISO C to GCC here),
# which would round the AVX-512 form differently.
set_source_files_properties(vm/ops_noise.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(ribbon_shade PUBLIC Threads::Threads ${CMAKE_DL_LIBS} PRIVATE mcpp::mcpp)

ribbon_add_gtest(libshade_test LABELS unit
  SOURCES
    base/diagnostics_test.cpp
    base/math_test.cpp
    base/params_test.cpp
    base/symbol_test.cpp
    builtins_test.cpp
    compiler/codegen_test.cpp
    compiler/corpus_test.cpp
    compiler/lexer_test.cpp
    compiler/optimize_test.cpp
    compiler/parser_test.cpp
    compiler/preprocess_test.cpp
    compiler/sema_test.cpp
    slo/shader_object_test.cpp
    vm/builtin_status_test.cpp
    vm/corpus_vm_test.cpp
    vm/plugin_test.cpp
    vm/conformance_test.cpp
    vm/vm_test.cpp
  LIBS ribbon_shade)
