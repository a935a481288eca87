// SPDX-License-Identifier: BSD-3-Clause
#include "render/mask_kernel.h"

#include <atomic>
#include <cstdlib>
#include <cstring>

namespace isoplane {
namespace {

MaskKernel startupKernel() {
    // A selector of speed alone: both kernels give the same bits (maskKernelRuns decides).
    const char* forced = std::getenv("ISOPLANE_MASK_KERNEL");
    if (forced && std::strcmp(forced, "baseline") == 0) return MaskKernel::Baseline;
    return maskKernelRuns(MaskKernel::Avx2) ? MaskKernel::Avx2 : MaskKernel::Baseline;
}

std::atomic<MaskKernel>& selected() {
    static std::atomic<MaskKernel> kernel{startupKernel()};
    return kernel;
}

}  // namespace

bool maskKernelRuns(MaskKernel k) {
    if (k == MaskKernel::Baseline) return true;
#if ISOPLANE_MASKS_AVX2
    return __builtin_cpu_supports("avx2");
#else
    return false;
#endif
}

MaskKernel maskKernel() { return selected().load(std::memory_order_relaxed); }

MaskKernel setMaskKernel(MaskKernel k) {
    const MaskKernel chosen = maskKernelRuns(k) ? k : MaskKernel::Baseline;
    selected().store(chosen, std::memory_order_relaxed);
    return chosen;
}

const char* maskKernelName(MaskKernel k) { return k == MaskKernel::Avx2 ? "avx2" : "baseline"; }

}  // namespace isoplane
