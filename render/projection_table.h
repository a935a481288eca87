// SPDX-License-Identifier: BSD-3-Clause
// The cell projection table lives in render/camera/projection_table.h; this path forwards there for
// the code that includes it here (the kernel and coverage headers).
#pragma once

#include "render/camera/projection_table.h"
