// SPDX-License-Identifier: BSD-3-Clause
#include "render/mask_kernel.h"

#include <atomic>
#include <cstdlib>
#include <cstring>

namespace isoplane {
namespace {

// The widest kernel that runs here and is no wider than k.
MaskKernel runningKernelUpTo(MaskKernel k) {
    while (k != MaskKernel::Baseline && !maskKernelRuns(k)) k = MaskKernel(int(k) - 1);
    return k;
}

MaskKernel startupKernel() {
    // A selector of speed alone: all kernels give the same bits (maskKernelRuns decides).
    const char* forced = std::getenv("ISOPLANE_MASK_KERNEL");
    MaskKernel k = MaskKernel::Avx2;
    if (forced && std::strcmp(forced, "baseline") == 0) k = MaskKernel::Baseline;
    if (forced && std::strcmp(forced, "avx512") == 0) k = MaskKernel::Avx512;
    return runningKernelUpTo(k);
}

std::atomic<MaskKernel>& selected() {
    static std::atomic<MaskKernel> kernel{startupKernel()};
    return kernel;
}

}  // namespace

bool maskKernelRuns(MaskKernel k) {
    if (k == MaskKernel::Baseline) return true;
#if ISOPLANE_MASKS_AVX2
    if (k == MaskKernel::Avx2) return __builtin_cpu_supports("avx2");
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2") &&
           __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512vl");
#else
    return false;
#endif
}

MaskKernel maskKernel() { return selected().load(std::memory_order_relaxed); }

MaskKernel setMaskKernel(MaskKernel k) {
    const MaskKernel chosen = runningKernelUpTo(k);
    selected().store(chosen, std::memory_order_relaxed);
    return chosen;
}

const char* maskKernelName(MaskKernel k) {
    return k == MaskKernel::Avx512 ? "avx512" : k == MaskKernel::Avx2 ? "avx2" : "baseline";
}

}  // namespace isoplane
