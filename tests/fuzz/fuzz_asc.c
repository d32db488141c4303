/* libFuzzer target: the ESRI ASCII grid reader (ports/file fsa_read_asc).
 * Properties: no crash or leak; on success a terrain of 4..FSA_TERRAIN_MAX_DIM
 * cells a side whose cells are finite or NaN (unknown), never infinite; on
 * failure no buffer and a message. */
#include "fuzz_util.h"

#include "fsa_files.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char name[64];
    fsa_terrain t;
    fsa_cell *cells = (fsa_cell *)1; /* must be overwritten */
    fsa_file_error err;
    fsa_file_status st;
    int fd = fuzz_memfile(data, size, name);
    if (fd < 0) {
        return 0;
    }
    st = fsa_read_asc(name, &t, &cells, &err);
    close(fd);
    if (st == FSA_FILE_OK) {
        int32_t i, j;
        FUZZ_CHECK(cells != NULL);
        FUZZ_CHECK(t.nx >= 4 && t.ny >= 4 && t.nx <= FSA_TERRAIN_MAX_DIM && t.ny <= FSA_TERRAIN_MAX_DIM);
        FUZZ_CHECK(isfinite(t.cell_m) && t.cell_m > 0.0 && isfinite(t.x0_m) && isfinite(t.y0_m));
        for (j = 0; j < t.ny; ++j) {
            for (i = 0; i < t.nx; ++i) {
                double h = fsa_terrain_sample(&t, i, j);
                FUZZ_CHECK(isfinite(h) || isnan(h));
            }
        }
        free(cells);
    } else {
        FUZZ_CHECK(cells == NULL);
        FUZZ_CHECK(err.msg[0] != '\0');
    }
    return 0;
}
