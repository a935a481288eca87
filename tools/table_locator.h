// Where the tools find a standard table (the set tablegen writes, one file per r, method, scheme
// and level, named by standardTableName in tablegen/generate.h), and the build of a missing one.
// A tool-layer library: it generates tables with the tablegen library, in the calling process.
#pragma once

#include <functional>
#include <string>

#include "runtime/isoplane.h"
#include "tablegen/generate.h"

namespace isoplane {

// dir/standardTableName(r, method, scheme, level); an empty dir is the working folder.
std::string standardTablePath(const std::string& dir, int r, Method method, Scheme scheme, double level);

// $ISOPLANE_TABLES when set and non-empty, else <repo>/tables/generated.
std::string defaultTableDir();

// Returns the path of the standard table in dir. When that file does not exist, first calls
// on_build(path) (when given: a tool tells its user why this run takes longer), then generates
// the table with `threads` threads and writes it atomically, creating dir if needed, with the
// compression tablegen uses by default, so that the file equals the one tablegen writes.
// Throws isoplane::Error naming the table when it cannot be generated or written.
std::string ensureStandardTable(const std::string& dir, int r, Method method, Scheme scheme, double level,
                                int threads, const std::function<void(const std::string& path)>& on_build = {});

}  // namespace isoplane
