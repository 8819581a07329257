// A consumer that links floe::native: its translation units compile for the SIMD level the
// installed floe was configured with, as floe::simd_level reports.
#include <floe/core/simd.hpp>

#include <cstdio>
#include <cstring>

int main() {
    std::printf("floe::simd_level %s, %d doubles a lane pack\n", floe::simd_level, floe::simd_lanes<double>);
    if (std::strcmp(floe::simd_level, FLOE_EXPECTED_SIMD) != 0) {
        std::printf("error: floe::native gave %s, the package records %s\n", floe::simd_level, FLOE_EXPECTED_SIMD);
        return 1;
    }
    return 0;
}
