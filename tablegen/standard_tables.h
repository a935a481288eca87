// SPDX-License-Identifier: BSD-3-Clause
// Where the tools find a standard table (the set tablegen writes, one file per r, method, scheme
// and level, named by standardTableName in tablegen/generate.h), and the build of a missing one.
// It generates a missing table with the tablegen library, in the calling process.
//
// The search order when no folder is given (docs/guide/install.md): $ISOPLANE_TABLES alone when
// set; else the user's data folder, then the installed share folder. A missing table is built in
// the user's data folder, since the share folder of an installation is usually read-only. The
// source tree of whoever built the program is never searched: an installed program must behave
// alike whoever compiled it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "runtime/isoplane.h"
#include "tablegen/generate.h"

namespace isoplane {

// dir/standardTableName(r, method, scheme, level); an empty dir is the working folder.
std::string standardTablePath(const std::string& dir, int r, Method method, Scheme scheme, double level);

// The user's table folder: $XDG_DATA_HOME/isoplane/tables when XDG_DATA_HOME is an absolute
// path, else $HOME/.local/share/isoplane/tables; "" when neither variable helps.
std::string userTableDir();

// The installed share folder of the running program: <folder of the executable>/../share/
// isoplane/tables (cmake --install and pip both put bin/ and share/ under one prefix); "" when
// the executable's path is unknown.
std::string installedTableDir();

// The folders searched, in order, when no folder is given: {$ISOPLANE_TABLES} when it is set and
// non-empty, else the user's folder and then installed_dir (each left out when empty or repeated).
std::vector<std::string> standardTableSearchPath(const std::string& installed_dir = installedTableDir());

// The folder that holds (or is to hold) a standard table: dir when non-empty (--tables, tables=);
// else the first folder of standardTableSearchPath(installed_dir) that has the file; else that
// path's first folder, where ensureStandardTable builds it. Error when the search path is empty
// (no $ISOPLANE_TABLES, no $HOME, no known executable).
std::string standardTableDir(const std::string& dir, int r, Method method, Scheme scheme, double level,
                             const std::string& installed_dir = installedTableDir());

// Returns the path of the standard table in dir. When that file does not exist, first calls
// on_build(path) (when given: a tool tells its user why this run takes longer), then generates
// the table with `threads` threads and writes it atomically, creating dir if needed, with the
// compression tablegen uses by default, so that the file equals the one tablegen writes.
// Throws isoplane::Error naming the table when it cannot be generated or written.
std::string ensureStandardTable(const std::string& dir, int r, Method method, Scheme scheme, double level,
                                int threads, const std::function<void(const std::string& path)>& on_build = {});

}  // namespace isoplane
