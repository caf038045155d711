#pragma once
// Included first in every file of an AVX-512 build (CMakeLists.txt, LIQSPH_ISA): GCC 12
// warns, inside Eigen's AVX-512 reductions, that the undefined vector an intrinsic starts
// from "may be used uninitialized" (GCC bug 105593, mended in GCC 13). A warning inside a
// header is judged by the pragmas around the header's first inclusion, so the intrinsics are
// included here once with that one warning off, and it stays on for every other line.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
