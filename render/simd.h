// SPDX-License-Identifier: BSD-3-Clause
// The renderer's vector types: common/simd.h (SSE4.1, or plain C++ with the same results). Code
// still written with SSE4.1 intrinsics gets them from there too, where the target has them.
#pragma once

#include "common/simd.h"
