/* libFuzzer target: the path CSV reader (ports/file fsa_read_path_csv).
 * Properties: no crash or leak; on success at least 2 finite vertices with
 * no repeated consecutive vertex; on failure no buffer and a message. */
#include "fuzz_util.h"

#include "fsa_files.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char name[64];
    double *xy = (double *)1; /* must be overwritten */
    int n = -1, i;
    fsa_file_error err;
    fsa_file_status st;
    int fd = fuzz_memfile(data, size, name);
    if (fd < 0) {
        return 0;
    }
    st = fsa_read_path_csv(name, &xy, &n, &err);
    close(fd);
    if (st == FSA_FILE_OK) {
        FUZZ_CHECK(xy != NULL && n >= 2);
        for (i = 0; i < 2 * n; ++i) {
            FUZZ_CHECK(isfinite(xy[i]));
        }
        for (i = 1; i < n; ++i) {
            FUZZ_CHECK(xy[2 * i] != xy[2 * i - 2] || xy[2 * i + 1] != xy[2 * i - 1]);
        }
        free(xy);
    } else {
        FUZZ_CHECK(xy == NULL);
        FUZZ_CHECK(err.msg[0] != '\0');
    }
    return 0;
}
