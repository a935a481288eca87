// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target for the scene-table path (tablegen --scene): a small volume made of the
// input's bytes -> its surface cells' quantized tuples (render/scene/scene_tuples.cpp) -> a
// scene subset of the exact48/96 table -> the file's bytes (formats/table/table_writer.cpp) ->
// Table::openMemory -> a look-up of every tuple the scene presented, none of which may be
// missing. Layout of the input: r, method and quantization, isovalue, clamp step, three dims,
// sample type, then the samples (zero-padded).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <vector>

#include "formats/table/table_writer.h"
#include "render/scene/scene_tuples.h"
#include "runtime/indexing.h"
#include "runtime/isoplane.h"
#include "tablegen/enumerate.h"
#include "tablegen/generate.h"

using namespace isoplane;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 8) return 0;
    const int r = 2 + data[0] % 3;
    const Scheme scheme = (data[0] & 0x10) && r % 2 == 0 ? Scheme::Exact96 : Scheme::Exact48;
    const Method method = Method(data[1] % 3);
    RenderOptions options;
    options.quant = QuantMode((data[1] >> 2) % 3);
    options.iso = data[2] == 255 ? NAN : data[2] - 64.0;
    const double steps[] = {1.0, 0.5, 2.0, 0.0, -1.0, 1e-9, 1e9, NAN};
    options.clamp_step = steps[data[3] % 8];
    const double level = (r - 1) / 2.0;
    Volume volume;
    volume.dims = {size_t(data[4] % 8 + 1), size_t(data[5] % 8 + 1), size_t(data[6] % 8 + 1)};
    const ScalarType types[] = {ScalarType::UInt8, ScalarType::Int16, ScalarType::Float32};
    volume.type = types[data[7] % 3];
    volume.source = "fuzz-scene";
    std::vector<uint8_t> samples(volume.byteCount() + 8, 0);
    std::memcpy(samples.data(), data + 8, std::min(size - 8, volume.byteCount()));
    volume.data = samples.data();  // vector storage is aligned for float
    static std::map<std::pair<int, int>, SchemeEnumeration> enumerations;
    auto key = std::make_pair(int(scheme), r);
    if (!enumerations.count(key)) enumerations.emplace(key, enumerateScheme(scheme, r, 1));
    const SchemeEnumeration& e = enumerations.at(key);
    try {
        const SceneTuples tuples = sceneTuples(volume, options, r, level);
        GeneratedTable generated = generateSceneTable(e, method, level, tuples.keys, 1);
        std::vector<SectionPayload> sections = tableSections(generated);
        const std::vector<uint8_t> bytes = encodeTableFile(generated.params, sections, data[1] >> 7 ? 1 : 0);
        const Table table = Table::openMemory(bytes.data(), bytes.size(), Verify::Full, "fuzz-scene.iptab");
        if (!table.info().scene_subset) __builtin_trap();
        for (uint32_t k : tuples.keys) {
            uint8_t v[8];
            keyToTuple(k, v);
            for (int i = 0; i < 8; ++i)
                if (v[i] >= r) __builtin_trap();  // the quantization left 0..r-1
            if (table.lookupFull(v).flags & kFlagMissing) __builtin_trap();
        }
    } catch (const Error&) {
    }
    return 0;
}
