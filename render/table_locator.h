// Where isorender finds its isoplane table: the standard set that tablegen writes, one file per
// (r, method, scheme, level) named isoplane-r{R}-{method}-{scheme}-L{level}.iptab, level printed
// with %g (e.g. isoplane-r8-edge-crossings-exact48-L3.5.iptab).
#pragma once

#include <string>

#include "runtime/isoplane.h"

namespace isoplane {

std::string standardTableFileName(int r, Method method, Scheme scheme, double level);
std::string standardTablePath(const std::string& dir, int r, Method method, Scheme scheme, double level);

// $ISOPLANE_TABLES when set and non-empty, else <repo>/tables/generated.
std::string defaultTableDir();

// Returns the path of the standard table, first running
//   <tablegen> --r R --method M --scheme S --level L --out DIR
// when the file does not exist (tablegen: the program of that name in the directory of
// program_path, e.g. isorender's argv[0]; else "tablegen" on PATH). Throws isoplane::Error if
// tablegen cannot be run, fails, or does not produce the file.
std::string ensureStandardTable(const std::string& dir, int r, Method method, Scheme scheme, double level,
                                const std::string& program_path);

}  // namespace isoplane
