// SPDX-License-Identifier: BSD-3-Clause
/* Opens the table given on the command line and looks up one 8-tuple with the C API:
 *   lookup_c TABLE v0 v1 v2 v3 v4 v5 v6 v7 */
#include <stdio.h>
#include <stdlib.h>

#include <isoplane/isoplane_c.h>

int main(int argc, char** argv) {
    isoplane_table* table;
    isoplane_table_info info;
    isoplane_lookup_result got;
    uint8_t v[8];
    int i;
    if (argc != 10) {
        fprintf(stderr, "usage: %s TABLE v0 v1 v2 v3 v4 v5 v6 v7\n", argv[0]);
        return 2;
    }
    table = isoplane_table_open(argv[1], ISOPLANE_VERIFY_FULL, ISOPLANE_LOAD_MAP);
    if (!table) {
        fprintf(stderr, "%s\n", isoplane_last_error());
        return 1;
    }
    if (isoplane_table_get_info(table, &info) != 0) {
        fprintf(stderr, "%s\n", isoplane_last_error());
        isoplane_table_close(table);
        return 1;
    }
    for (i = 0; i < 8; ++i) {
        const int value = atoi(argv[2 + i]);
        if (value < 0 || value >= info.r) {
            fprintf(stderr, "value %d is outside 0..%d\n", value, info.r - 1);
            isoplane_table_close(table);
            return 2;
        }
        v[i] = (uint8_t)value;
    }
    if (isoplane_table_lookup(table, v, &got) != 0) {
        fprintf(stderr, "%s\n", isoplane_last_error());
        isoplane_table_close(table);
        return 1;
    }
    printf("isoplane %s r %d level %g %s %s entries %llu\n", isoplane_version(), info.r, info.level,
           info.method_name, info.scheme_name, (unsigned long long)info.entries);
    printf("entry %u area %.9g normal %.9g %.9g %.9g residual %.9g flags %u\n", (unsigned)got.entry, got.area,
           got.normal[0], got.normal[1], got.normal[2], got.residual, (unsigned)got.flags);
    isoplane_table_close(table);
    return 0;
}
