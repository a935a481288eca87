// SPDX-License-Identifier: BSD-3-Clause
// isoplane-hdf5-check FILE DATASET: reads one HDF5 dataset as isoplane's HDF5 reader does, in a
// process of its own, and exits 0 when it read, 1 when the reader refused the file. It exists so
// that the volume reader can let libhdf5 meet an untrusted file first where a crash costs only
// this process (formats/volume/volume.h, VolumeLoadOptions::isolate_hdf5); it is started by
// posix_spawn, never by hand, and prints nothing.
#include <cstdio>
#include <string>

#include "formats/volume/volume.h"
#include "runtime/isoplane.h"

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: isoplane-hdf5-check FILE DATASET (started by isoplane's HDF5 reader)\n");
        return 2;
    }
    isoplane::VolumeLoadOptions options;
    options.isolate_hdf5 = false;  // this is the isolation
    try {
        isoplane::loadVolume(std::string(argv[1]) + ":" + argv[2], options);
    } catch (const isoplane::Error&) {
        return 1;
    }
    return 0;
}
