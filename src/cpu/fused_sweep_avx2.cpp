// The CPU's fused sweep (kernels/pair_forces.hpp FusedForces::sweep) built
// for AVX2, so that its bond pass can take four bonds at a time in 256-bit
// packed doubles (BondPairPass::four). CMakeLists.txt builds this file alone
// with -mavx2 (no -mfma: -ffp-contract=off stays, so no operation fuses and
// the bits are the scalar law's, core/packed_double.hpp) and -fno-weak, and
// ParticleSystem calls it only where the processor has AVX2
// (fusedSweepAvx2Runs).
//
// Why -fno-weak: every inline function and template this file instantiates
// (the force laws, the gather, the contact pass) would otherwise be a weak
// symbol, merged at link time with the other files' copies of the same
// name, and the linker may keep this file's AVX2 copy for all of them: the
// binary would then fault on a processor without AVX2 even with four lanes
// off. -fno-weak makes every such copy local to this file; the one global
// symbol it defines is fusedSweepAvx2 (test cpu_avx2_sweep_symbols checks
// the object file for any other).
#if !defined(__AVX2__) || defined(__FMA__)
#error "fused_sweep_avx2.cpp is built with -mavx2 and without -mfma (CMakeLists.txt)"
#endif
#include "icedem/kernels/pair_forces.hpp"

namespace icedem {

void fusedSweepAvx2(const FusedForces& body, int a, int b, int done) { body.sweep(a, b, done); }

}  // namespace icedem
