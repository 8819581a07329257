// A consumer that links floe::floe alone: floe adds no target flags, so without flags of its
// own it compiles for the compiler's baseline (no AVX).
#include <floe/core/simd.hpp>

#if (defined(__AVX2__) || defined(__AVX512F__) || defined(__FMA__)) && !defined(FLOE_CONSUMER_OWN_TARGET_FLAGS)
#error "floe::floe brought AVX target flags to a consumer that did not ask for them"
#endif

int main() { return floe::simd_lanes<double> > 0 ? 0 : 1; }
