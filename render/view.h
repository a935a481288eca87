// SPDX-License-Identifier: BSD-3-Clause
// The camera lives in render/camera/camera.h; this path forwards there for the code that includes
// it here (the kernel and coverage headers).
#pragma once

#include "render/camera/camera.h"
