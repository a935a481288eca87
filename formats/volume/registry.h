// SPDX-License-Identifier: BSD-3-Clause
// The volume formats as rows, one per format in detection order: how a volume argument is
// recognised, loaded whole, loaded as a z slab, which files it reads, and how help texts name it.
// loadVolume, loadVolumeOrBuiltin, loadVolumeSlab and volumeFiles dispatch through these rows
// only, and the tools' and Python's lists of input formats are volumeFormatsHelp(); a new format
// is its reader and one row (docs/design/registries.md).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "formats/volume/slab.h"
#include "formats/volume/volume.h"

namespace isoplane {

struct VolumeFormat {
    const char* name;  // "NRRD", "NIfTI-1", ...: for messages and docs
    const char* help;  // how an argument names it in help texts: ".nhdr/.nrrd"
    // True when `spec` is this format's. Rows are tried in order and the first that detects a
    // spec reads it, so a row may rely on the rows before it having declined.
    bool (*detects)(const std::string& spec, const VolumeLoadOptions& options);
    // The whole volume; throws Error naming the file on any problem.
    Volume (*load)(const std::string& spec, const VolumeLoadOptions& options);
    // The planes choose(dims) by the cheapest means the format allows; null: the whole volume is
    // loaded and the planes taken from it (volumeSlabOfWhole).
    VolumeSlab (*load_slab)(const std::string& spec, const VolumeLoadOptions& options, const ZRangeChooser& choose);
    // The files the spec reads (volume.h, volumeFiles); null: the spec itself.
    std::vector<std::string> (*files)(const std::string& spec);
    // A built-in volume (builtin:NAME): no file; loadVolume leaves it to loadVolumeOrBuiltin.
    bool built_in;
};

// Every row, in detection order; the last one (a headerless raw file) detects every spec.
const std::vector<VolumeFormat>& volumeFormats();

// The first row that detects `spec`; with include_built_in false the built-in row is skipped
// (loadVolume's choice). Never null: the raw row takes what no other row does.
const VolumeFormat& volumeFormatOf(const std::string& spec, const VolumeLoadOptions& options,
                                   bool include_built_in = true);

// The rows' help names joined, the built-ins last: "FILE.h5:/dataset, .nhdr/.nrrd, ..., or
// builtin:sphere[:N], or builtin:marschner-lobb[:N]", the list every tool's help and the Python
// docstrings give for a volume argument. With width > 0 a line break and `indent` replace the
// space before an item that would end past column `width`, the text starting at first_column.
std::string volumeFormatsHelp(size_t first_column = 0, size_t width = 0, const std::string& indent = "");

// The planes choose(dims) of loadVolumeOrBuiltin(spec): a view into its mapping when the whole
// volume is mapped ("mapped"), else a copy of the planes ("copied").
VolumeSlab volumeSlabOfWhole(const std::string& spec, const VolumeLoadOptions& options, const ZRangeChooser& choose);

}  // namespace isoplane
