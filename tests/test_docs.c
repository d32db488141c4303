/* The design note is the repository's own (docs/model.md): every citation
 * "docs/model.md §Name" anywhere in the tree names a section the note has
 * (its "## §Name" headings, each with an anchor), and nothing cites the
 * old out-of-tree note any more. Reads $FSA_REPO with grep (text files,
 * build/ and .git/ left out). */
#define _POSIX_C_SOURCE 200809L /* popen */

#include <stdlib.h>
#include <string.h>

#include "support.h"

#define LINE_MAX_LEN 4096
#define MAX_SECTIONS 64
#define NAME_MAX_LEN 64

static const char *repo(void)
{
    const char *r = getenv("FSA_REPO"); /* set by scripts/run-tests.sh */
    return r != NULL ? r : ".";
}

static char g_names[MAX_SECTIONS][NAME_MAX_LEN];
static int g_n;

/* The section names of docs/model.md: "## §Name — ..." headings, each
 * preceded by an <a id="..."> anchor line. */
static int read_sections(void **state)
{
    char path[1024], line[LINE_MAX_LEN], prev[LINE_MAX_LEN] = "";
    FILE *f;
    (void)state;
    snprintf(path, sizeof path, "%s/docs/model.md", repo());
    f = fopen(path, "r");
    if (f == NULL) {
        fprintf(stderr, "cannot open %s\n", path);
        return -1;
    }
    g_n = 0;
    while (fgets(line, sizeof line, f) != NULL) {
        line[strcspn(line, "\r\n")] = '\0';
        if (strncmp(line, "## \xC2\xA7", 5) == 0) {
            const char *name = line + 5, *end = strstr(name, " \xE2\x80\x94"); /* " —" */
            size_t len = end != NULL ? (size_t)(end - name) : strlen(name);
            if (g_n >= MAX_SECTIONS || len == 0 || len >= NAME_MAX_LEN ||
                strncmp(prev, "<a id=\"", 7) != 0) {
                fprintf(stderr, "docs/model.md: heading \"%s\" without an anchor line\n", line);
                fclose(f);
                return -1;
            }
            memcpy(g_names[g_n], name, len);
            g_names[g_n][len] = '\0';
            g_n++;
        }
        strcpy(prev, line);
    }
    fclose(f);
    return 0;
}

/* The longest section name that text starts with, or -1. */
static int section_at(const char *text)
{
    int i, best = -1;
    size_t best_len = 0;
    for (i = 0; i < g_n; ++i) {
        size_t len = strlen(g_names[i]);
        if (strncmp(text, g_names[i], len) == 0 && len > best_len) {
            best = i;
            best_len = len;
        }
    }
    return best;
}

static void test_note_has_its_sections(void **state)
{
    static const char *const needed[] = {"Frames",  "Vehicle", "Pose",        "Path",
                                         "Planes",  "Half-planes", "FSA",     "Margins",
                                         "Exact3D", "Governor", "Closed forms", "Conventions"};
    size_t k;
    (void)state;
    print_message("docs/model.md: %d sections\n", g_n);
    for (k = 0; k < sizeof needed / sizeof needed[0]; ++k) {
        if (section_at(needed[k]) < 0 || strcmp(g_names[section_at(needed[k])], needed[k]) != 0) {
            fail_msg("docs/model.md has no section \xC2\xA7%s", needed[k]);
        }
    }
}

/* Every "docs/model.md" in the tree followed (within the rest of its
 * line, after a closing backtick or not) by "§Name", "§A and §B", "§A,
 * §B": each § there must start a section name. */
static void test_every_citation_resolves(void **state)
{
    char cmd[2048], line[LINE_MAX_LEN];
    FILE *p;
    int cites = 0, bad = 0;
    (void)state;
    snprintf(cmd, sizeof cmd,
             /* from inside the tree: grep skips a command-line directory whose
              * name matches --exclude-dir (a clone named build) */
             "cd '%s' && grep -rIn --exclude-dir=.git --exclude-dir=build -F 'docs/model.md' .",
             repo());
    p = popen(cmd, "r");
    assert_non_null(p);
    while (fgets(line, sizeof line, p) != NULL) {
        const char *at = line;
        line[strcspn(line, "\r\n")] = '\0';
        while ((at = strstr(at, "docs/model.md")) != NULL) {
            const char *s = at + strlen("docs/model.md");
            /* the §s of this citation: up to the next citation of any file */
            const char *stop = strstr(s, ".md");
            while ((s = strstr(s, "\xC2\xA7")) != NULL && (stop == NULL || s < stop)) {
                if (strncmp(s + 2, "Name", 4) == 0) { /* the form itself, "§Name" */
                    s += 2;
                    continue;
                }
                cites++;
                if (section_at(s + 2) < 0) {
                    bad++;
                    print_error("no such section: %.60s\n  in %s\n", s, line);
                }
                s += 2;
            }
            at += strlen("docs/model.md");
        }
    }
    assert_int_equal(pclose(p) >> 8 <= 1, 1); /* grep: 0 found, 1 none */
    print_message("%d section citations of docs/model.md, %d unresolved\n", cites, bad);
    assert_true(cites > 0);
    assert_int_equal(bad, 0);
}

static void test_no_out_of_tree_note(void **state)
{
    char cmd[2048], line[LINE_MAX_LEN];
    FILE *p;
    int n = 0;
    (void)state;
    /* The old note's name, spelt so that this file does not match itself. */
    snprintf(cmd, sizeof cmd,
             "cd '%s' && grep -rIn --exclude-dir=.git --exclude-dir=build --exclude=CHANGELOG.md "
             "--exclude=cite-model.py '[M]ODEL\\.md' .",
             repo());
    p = popen(cmd, "r");
    assert_non_null(p);
    while (fgets(line, sizeof line, p) != NULL) {
        n++;
        print_error("cites the out-of-tree note, not docs/model.md (scripts/cite-model.py rewrites it): %s", line);
    }
    assert_int_equal(pclose(p) >> 8 <= 1, 1);
    assert_int_equal(n, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_note_has_its_sections),
        cmocka_unit_test(test_every_citation_resolves),
        cmocka_unit_test(test_no_out_of_tree_note),
    };
    return cmocka_run_group_tests_name("docs", tests, read_sections, NULL);
}
