// Paged, lazily filled intensity table (paper section 4.2); see intensity_table.h for the layout
// and the thread-safety argument.
#include "render/intensity_table.h"

#include <cmath>

namespace isoplane {

IntensityTable::IntensityTable(int r, const Lighting& lighting, const std::array<double, 3>& d)
    : r_(r), page_count_(size_t(r) * r * r * r), lighting_(lighting), d_(d),
      pages_(new std::atomic<std::atomic<uint32_t>*>[page_count_]) {
    for (size_t i = 0; i < page_count_; ++i) pages_[i].store(nullptr, std::memory_order_relaxed);
}

IntensityTable::~IntensityTable() {
    for (size_t i = 0; i < page_count_; ++i) delete[] pages_[i].load(std::memory_order_relaxed);
}

std::atomic<uint32_t>* IntensityTable::installPage(uint32_t hi) {
    std::atomic<uint32_t>* fresh = new std::atomic<uint32_t>[page_count_];
    for (size_t i = 0; i < page_count_; ++i) fresh[i].store(0, std::memory_order_relaxed);
    std::atomic<uint32_t>* expected = nullptr;
    if (pages_[hi].compare_exchange_strong(expected, fresh, std::memory_order_acq_rel)) {
        pages_allocated_.fetch_add(1, std::memory_order_relaxed);
        return fresh;
    }
    delete[] fresh;
    return expected;
}

uint32_t IntensityTable::computeEntry(std::atomic<uint32_t>& slot, const double normal[3], bool* computed_now) {
    const std::array<double, 3> outward{-normal[0], -normal[1], -normal[2]};
    const std::array<double, 3> c = shade(lighting_, outward, d_);
    uint32_t e = kIntensityComputed;
    for (int k = 0; k < 3; ++k) e |= uint32_t(std::lround(c[k] * 255.0)) << (8 * k);
    uint32_t expected = 0;
    if (slot.compare_exchange_strong(expected, e, std::memory_order_relaxed)) {
        if (computed_now) *computed_now = true;
        return e;
    }
    return expected;
}

}  // namespace isoplane
