/* Tests that run a tool of the build as a subprocess: the tool's path and
 * a fresh scratch directory to work in. Include after the POSIX headers
 * (getcwd, mkdtemp, chdir: _POSIX_C_SOURCE 200809L or _DEFAULT_SOURCE). */
#ifndef FSA_TEST_SCRATCH_H
#define FSA_TEST_SCRATCH_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* exe = $FSA_BUILD/tool (FSA_BUILD relative to the starting directory,
 * which goes to home); then mkdtemp(dir_template) and chdir into it.
 * 0, or -1 with the reason on stderr when FSA_BUILD is not set. */
static int enter_scratch(const char *tool, char *exe, size_t exe_size, char *home,
                         size_t home_size, char *dir_template)
{
    const char *build = getenv("FSA_BUILD");
    if (build == NULL) {
        fprintf(stderr, "FSA_BUILD is not set (scripts/run-tests.sh sets it)\n");
        return -1;
    }
    if (getcwd(home, home_size) == NULL) {
        return -1;
    }
    if (build[0] == '/') {
        snprintf(exe, exe_size, "%s/%s", build, tool);
    } else {
        snprintf(exe, exe_size, "%s/%s/%s", home, build, tool);
    }
    return mkdtemp(dir_template) != NULL && chdir(dir_template) == 0 ? 0 : -1;
}

/* Leave the scratch directory: unlink the n files a test may have made
 * there, chdir back home and remove it. 0, or -1. */
static inline int leave_scratch(const char *const names[], size_t n, const char *home,
                                const char *dir)
{
    size_t k;
    for (k = 0; k < n; ++k) {
        unlink(names[k]);
    }
    return chdir(home) == 0 ? rmdir(dir) : -1;
}

/* Split a CSV line (modified) at its commas, keeping empty fields: the
 * number of fields (at most max, checked). Needs cmocka (support.h). */
static inline int csv_split(char *line, char **field, int max)
{
    int n = 0;
    for (;;) {
        char *comma = strchr(line, ',');
        assert_true(n < max);
        field[n++] = line;
        if (comma == NULL) {
            return n;
        }
        *comma = '\0';
        line = comma + 1;
    }
}

#endif
