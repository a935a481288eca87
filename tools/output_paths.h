// SPDX-License-Identifier: BSD-3-Clause
// The one check every tool that writes makes before it writes anything (docs/guide/tools.md): no output
// may be one of the command's inputs, or another of its outputs. Writes are atomic renames
// (formats/file_io.h), so an output named like an input replaces it whole, silently: an image
// over the volume's data file, an HDF5 export over the table it reads.
#pragma once

#include <string>
#include <vector>

#include "formats/volume/volume.h"

namespace isoplane {
namespace cli {

// A file of a command line and how its messages name it: "-o", "--table", "INPUT's data file".
struct CommandFile {
    std::string path;
    std::string role;
};

// Throws isoplane::Error naming both files and their roles when an output is the same file as an
// input or as an earlier output. Same file: for an existing file, the same device and inode once
// symbolic links are followed (a hard link or a link to it is the file); for a name that does not
// exist yet, the same name in the same folder once the folder's links are resolved (two outputs
// yet to be written, or an input yet to be built such as a missing standard table). Empty paths
// are left out. Costs one stat and at most one realpath of each file's folder per file: fine for
// the 200,000 names of the longest sequence.
void refuseOutputsOverInputs(const std::vector<CommandFile>& inputs, const std::vector<CommandFile>& outputs);

// A volume argument's files (formats/volume/volume.h: volumeFiles) as inputs: `role` for the
// file named, "ROLE's data file" for the data file its NRRD header names.
inline std::vector<CommandFile> volumeInputs(const std::string& spec, const std::string& role = "INPUT") {
    std::vector<CommandFile> files;
    for (const std::string& path : volumeFiles(spec)) files.push_back({path, files.empty() ? role : role + "'s data file"});
    return files;
}

}  // namespace cli
}  // namespace isoplane
