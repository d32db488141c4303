/* One version everywhere (docs/versioning.md): include/fsa/version.h, the
 * fsa.pc that `make install` writes into a DESTDIR (with the version.h it
 * installs), and the newest released version of CHANGELOG.md must agree;
 * the changelog keeps the Keep a Changelog layout (an [Unreleased] section
 * first, then releases newest first, each "## [X.Y.Z] - YYYY-MM-DD", with
 * the standard subsections only).
 * Runs `make install` from $FSA_REPO with B=$FSA_BUILD (the library the
 * suite was built with), so nothing is rebuilt and the build's own install
 * rule is the one checked; where the Makefile splits the core's part of
 * the install (headers, libfsa.a, fsa.pc) into `install-core`, that part
 * alone, so that a build without every tool (make coverage's) can run it. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, popen */

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "support.h"

#include "fsa/version.h"

#define LINE_MAX_LEN 512
#define MAX_RELEASES 64

static const char *repo(void)
{
    const char *r = getenv("FSA_REPO"); /* set by scripts/run-tests.sh */
    return r != NULL ? r : ".";
}

/* "X.Y.Z" into three non-negative numbers; 0 unless exactly that form. */
static int parse_semver(const char *s, int v[3])
{
    char tail;
    return sscanf(s, "%d.%d.%d%c", &v[0], &v[1], &v[2], &tail) == 3 && v[0] >= 0 && v[1] >= 0 &&
           v[2] >= 0;
}

static int semver_cmp(const int a[3], const int b[3])
{
    int i;
    for (i = 0; i < 3; ++i) {
        if (a[i] != b[i]) {
            return a[i] < b[i] ? -1 : 1;
        }
    }
    return 0;
}

static void test_header_is_consistent(void **state)
{
    char s[64];
    int v[3];
    (void)state;
    snprintf(s, sizeof s, "%d.%d.%d", FSA_VERSION_MAJOR, FSA_VERSION_MINOR, FSA_VERSION_PATCH);
    assert_string_equal(s, FSA_VERSION_STRING);
    assert_true(parse_semver(FSA_VERSION_STRING, v));
}

/* The changelog's release headings in file order; returns how many. */
typedef struct release {
    char version[32];
    char date[16];
} release;

static int read_changelog(release rel[MAX_RELEASES], int *unreleased_first)
{
    char path[1024], line[LINE_MAX_LEN];
    FILE *f;
    int n = 0, seen_unreleased = 0, lineno = 0;
    snprintf(path, sizeof path, "%s/CHANGELOG.md", repo());
    f = fopen(path, "r");
    if (f == NULL) {
        fail_msg("cannot open %s", path);
    }
    *unreleased_first = 0;
    while (fgets(line, sizeof line, f) != NULL) {
        lineno++;
        line[strcspn(line, "\r\n")] = '\0';
        if (lineno == 1 && strcmp(line, "# Changelog") != 0) {
            fail_msg("CHANGELOG.md:1: want \"# Changelog\", have \"%s\"", line);
        }
        if (strncmp(line, "### ", 4) == 0) {
            static const char *const kinds[] = {"Added", "Changed", "Deprecated",
                                                "Removed", "Fixed", "Security"};
            size_t k;
            int ok = 0;
            for (k = 0; k < sizeof kinds / sizeof kinds[0]; ++k) {
                ok |= strcmp(line + 4, kinds[k]) == 0;
            }
            if (!ok) {
                fail_msg("CHANGELOG.md:%d: \"%s\" is not a Keep a Changelog section", lineno, line);
            }
        } else if (strncmp(line, "## ", 3) == 0) {
            char ver[32], date[16], tail;
            int y, mo, d, v[3];
            if (strcmp(line, "## [Unreleased]") == 0) {
                if (seen_unreleased || n > 0) {
                    fail_msg("CHANGELOG.md:%d: [Unreleased] must come once, first", lineno);
                }
                seen_unreleased = 1;
                *unreleased_first = 1;
                continue;
            }
            if (sscanf(line, "## [%31[0-9.]] - %15s%c", ver, date, &tail) != 2 ||
                !parse_semver(ver, v) || sscanf(date, "%4d-%2d-%2d", &y, &mo, &d) != 3 ||
                strlen(date) != 10 || mo < 1 || mo > 12 || d < 1 || d > 31) {
                fail_msg("CHANGELOG.md:%d: want \"## [X.Y.Z] - YYYY-MM-DD\", have \"%s\"", lineno,
                         line);
            }
            assert_true(n < MAX_RELEASES);
            strcpy(rel[n].version, ver);
            strcpy(rel[n].date, date);
            n++;
        }
    }
    fclose(f);
    return n;
}

static void test_changelog_latest_is_the_header(void **state)
{
    release rel[MAX_RELEASES];
    int n, i, unreleased_first;
    (void)state;
    n = read_changelog(rel, &unreleased_first);
    assert_true(unreleased_first);
    assert_true(n >= 1);
    print_message("CHANGELOG.md: latest release %s (%s), version.h %s\n", rel[0].version,
                  rel[0].date, FSA_VERSION_STRING);
    assert_string_equal(rel[0].version, FSA_VERSION_STRING);
    for (i = 1; i < n; ++i) { /* newest first: versions falling, dates not rising */
        int a[3], b[3];
        assert_true(parse_semver(rel[i - 1].version, a) && parse_semver(rel[i].version, b));
        if (semver_cmp(a, b) <= 0 || strcmp(rel[i - 1].date, rel[i].date) < 0) {
            fail_msg("CHANGELOG.md: %s (%s) listed above %s (%s)", rel[i - 1].version,
                     rel[i - 1].date, rel[i].version, rel[i].date);
        }
    }
}

/* The value of "Key: value" in a pkg-config file, or of the #define in a
 * header ("#define NAME \"value\""), into out; 1 if found. */
static int read_field(const char *path, const char *prefix, char *out, size_t size)
{
    char line[LINE_MAX_LEN];
    FILE *f = fopen(path, "r");
    int found = 0;
    size_t np = strlen(prefix);
    if (f == NULL) {
        return 0;
    }
    while (!found && fgets(line, sizeof line, f) != NULL) {
        line[strcspn(line, "\r\n")] = '\0';
        if (strncmp(line, prefix, np) == 0) {
            const char *v = line + np;
            size_t len;
            while (*v == ' ' || *v == '"') {
                v++;
            }
            len = strcspn(v, "\"");
            if (len + 1 <= size) {
                memcpy(out, v, len);
                out[len] = '\0';
                found = 1;
            }
        }
    }
    fclose(f);
    return found;
}

/* The install target that writes fsa.pc: install-core if the Makefile
 * has one, else install. */
static const char *install_target(void)
{
    char path[1024], line[LINE_MAX_LEN];
    const char *target = "install";
    FILE *f;
    snprintf(path, sizeof path, "%s/Makefile", repo());
    f = fopen(path, "r");
    if (f == NULL) {
        fail_msg("cannot open %s", path);
    }
    while (fgets(line, sizeof line, f) != NULL) {
        if (strncmp(line, "install-core:", 13) == 0) {
            target = "install-core";
        }
    }
    fclose(f);
    return target;
}

static void test_installed_pc_and_header(void **state)
{
    char dir[] = "/tmp/fsa_test_version_XXXXXX", cmd[4096], pc[1200], hdr[1200], got[64];
    const char *build = getenv("FSA_BUILD"), *target = install_target();
    int rc;
    (void)state;
    if (build == NULL) {
        fail_msg("FSA_BUILD is not set (scripts/run-tests.sh sets it)");
    }
    assert_non_null(mkdtemp(dir));
    /* A fresh make, not the one that may have started this suite (its
     * jobserver is not ours); the build's library as it is. */
    snprintf(cmd, sizeof cmd,
             "env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make --no-print-directory -s -C '%s' "
             "B='%s' PREFIX=/usr/local DESTDIR='%s' %s >'%s/install.log' 2>&1",
             repo(), build, dir, target, dir);
    rc = system(cmd);
    if (rc != 0) {
        snprintf(cmd, sizeof cmd, "cat '%s/install.log' >&2", dir);
        rc = system(cmd) == 0 ? rc : rc; /* the log is evidence only */
        fail_msg("make %s into %s failed (%d)", target, dir, rc);
    }
    print_message("make %s into a DESTDIR\n", target);
    snprintf(pc, sizeof pc, "%s/usr/local/lib/pkgconfig/fsa.pc", dir);
    snprintf(hdr, sizeof hdr, "%s/usr/local/include/fsa/version.h", dir);
    assert_true(read_field(pc, "Version:", got, sizeof got));
    print_message("fsa.pc Version: %s, version.h %s\n", got, FSA_VERSION_STRING);
    assert_string_equal(got, FSA_VERSION_STRING);
    assert_true(read_field(hdr, "#define FSA_VERSION_STRING", got, sizeof got));
    assert_string_equal(got, FSA_VERSION_STRING);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_header_is_consistent),
        cmocka_unit_test(test_changelog_latest_is_the_header),
        cmocka_unit_test(test_installed_pc_and_header),
    };
    return cmocka_run_group_tests_name("version", tests, NULL, NULL);
}
