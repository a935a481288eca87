// Table look-ups (paper section 4.1, "In accessing the compressed table ... we apply the inverse
// adjoint of this transformation in extracting the normal vector"): rank the tuple, read the
// entry, carry the normal back with M^T (runtime/symmetry.h).
#include <cstring>

#include "formats/table/table_reader.h"
#include "runtime/indexing.h"
#include "runtime/isoplane.h"

namespace isoplane {

// n_v[axis[k]] = sign[k] * n[k] for every symmetry, as floats, so the back-transform is three
// multiplies and no branch.
struct NormalTransform {
    uint8_t axis[3];
    float sign[3];
};

class TableImpl {
public:
    OpenedTableFile file;
    TableInfo info;
    PaperIndexer paper;
    NormalTransform transform[kSymmetryCount];
    const Isoplane* geometry;
    const uint32_t* remap;

    TableImpl(OpenedTableFile f)
        : file(std::move(f)), paper(int(file.header.range)), geometry(file.sections.geometry),
          remap(file.sections.remap) {
        const TableFileHeader& h = file.header;
        info.r = int(h.range);
        info.level = h.level;
        info.method = Method(h.method);
        info.scheme = Scheme(h.scheme);
        info.entries = h.entry_count;
        info.index_entries = h.index_count;
        info.scene_subset = h.flags & kHeaderFlagSceneSubset;
        info.generator = std::string(h.generator);
        for (int g = 0; g < kSymmetryCount; ++g) {
            const CubeSymmetry& s = cubeSymmetries()[g];
            for (int k = 0; k < 3; ++k) {
                transform[g].axis[k] = s.axis[k];
                transform[g].sign[k] = float(s.matrix[k][s.axis[k]]);
            }
        }
    }

    Isoplane back(const Isoplane& e, int g, bool complement) const {
        const NormalTransform& t = transform[g];
        const float flip = complement ? -1.0f : 1.0f;
        Isoplane out;
        out.area = e.area;
        for (int k = 0; k < 3; ++k) out.normal[t.axis[k]] = flip * t.sign[k] * e.normal[k];
        return out;
    }

    // Entry index, symmetry and complement for v; entry = UINT64_MAX when missing.
    Rank rank(const uint8_t v[8]) const {
        switch (info.scheme) {
            case Scheme::Full: {
                Rank out;
                out.entry = fullIndex(v, info.r);
                return out;
            }
            case Scheme::Paper: return paper.rank(v);
            default: return rankThroughRemap(paper, remap, v);
        }
    }
};

Table::Table(std::unique_ptr<TableImpl> impl) : impl_(std::move(impl)) {}
Table::Table(Table&&) noexcept = default;
Table& Table::operator=(Table&&) noexcept = default;
Table::~Table() = default;

Table Table::open(const std::string& path, Verify verify) {
    return Table(std::make_unique<TableImpl>(openTableFile(path, verify)));
}

const TableInfo& Table::info() const { return impl_->info; }

Isoplane Table::lookup(const uint8_t v[8], bool* missing) const {
    const TableImpl& t = *impl_;
    if (t.info.scheme == Scheme::Full) return t.geometry[fullIndex(v, t.info.r)];
    const Rank rank = t.rank(v);
    if (rank.missing) {
        if (missing) *missing = true;
        return Isoplane{{0, 0, 0}, 0};
    }
    return t.back(t.geometry[rank.entry], rank.symmetry, rank.complement);
}

LookupResult Table::lookupFull(const uint8_t v[8]) const {
    const TableImpl& t = *impl_;
    const Rank rank = t.rank(v);
    LookupResult out{};
    if (rank.missing) {
        out.flags = kFlagMissing;
        out.entry = UINT32_MAX;
        return out;
    }
    out.plane = t.back(t.geometry[rank.entry], rank.symmetry, rank.complement);
    out.residual = t.file.sections.residuals[rank.entry];
    out.flags = t.file.sections.flags[rank.entry];
    out.entry = uint32_t(rank.entry);
    return out;
}

void Table::lookupBatch(const uint8_t* tuples, size_t n, Isoplane* out) const {
    for (size_t i = 0; i < n; ++i) out[i] = lookup(tuples + 8 * i);
}

const Isoplane* Table::geometry() const { return impl_->geometry; }
const uint8_t* Table::flags() const { return impl_->file.sections.flags; }
const float* Table::residuals() const { return impl_->file.sections.residuals; }
const uint32_t* Table::remap() const { return impl_->remap; }
const float* Table::entryErrors() const { return impl_->file.sections.entry_errors; }
size_t Table::entryErrorStride() const { return impl_->file.sections.entry_error_stride; }

}  // namespace isoplane
