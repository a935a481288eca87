// SPDX-License-Identifier: BSD-3-Clause
#include "render/table_answers.h"

namespace isoplane {

TableAnswerVerdict judgeTableAnswers(const RenderStats& st, const std::string& table, const std::string& input) {
    TableAnswerVerdict v;
    const std::string audit = "; check the table with tableaudit " + table;
    if (st.table_answers_nonfinite) {
        v.failure = table + ": " + std::to_string(st.table_answers_nonfinite) +
                    " of its answers for this image have a normal or area that is not a finite number" + audit;
        return v;
    }
    const bool blank = st.surface_cells > 0 && st.cells_composited == 0 && st.cells_occluded == 0;
    if (st.table_answers_contradicting) {
        const std::string what = std::to_string(st.table_answers_contradicting) +
                                 " of its answers for this image give no area to cells that cross the level";
        if (blank)
            v.failure = table + ": " + what + ", and the image of " + std::to_string(st.surface_cells) +
                        " surface cells is blank" + audit;
        else if (2 * st.table_answers_contradicting >= st.distinct_entries)
            v.failure = table + ": " + what + " (of " + std::to_string(st.distinct_entries) +
                        " distinct cell tuples): the image would be wrong" + audit;
        else
            v.warning = table + ": " + what + audit;
    } else if (blank && st.backfacing_cells < st.surface_cells) {
        v.warning = input + ": none of the " + std::to_string(st.surface_cells - st.backfacing_cells) +
                    " surface cells that face the eye was drawn; the image is blank";
    }
    return v;
}

}  // namespace isoplane
