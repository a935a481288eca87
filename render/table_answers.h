// SPDX-License-Identifier: BSD-3-Clause
// What one image's counters say of the table that drew it (RenderStats::table_answers_*). A table
// can pass every checksum and still answer nonsense (crafted, or written by a broken generator):
// that must not give a quiet blank or wrong image. The renderer counts, once per distinct tuple,
// answers that are not finite and answers that give no area to a tuple crossing the level
// without flagging it ambiguous or a hole; a sound table has none of the second kind (every tuple
// of r = 2..5 of every method checked, docs/design/hostile-inputs.md). The verdict is the one rule that
// isorender, the Python module and other callers apply.
#pragma once

#include <string>

#include "render/renderer.h"

namespace isoplane {

struct TableAnswerVerdict {
    std::string failure;  // non-empty: the image is wrong and must not be used (say this, fail)
    std::string warning;  // non-empty: the image may be used, but this is to be said
};

// Non-finite answers fail; contradicting answers fail when they are at least half of the image's
// distinct tuples or leave a non-empty surface blank, and warn otherwise; a blank image of a
// surface that faces the eye warns. `table` and `input` name the files in the messages.
TableAnswerVerdict judgeTableAnswers(const RenderStats& st, const std::string& table, const std::string& input);

}  // namespace isoplane
