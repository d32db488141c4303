/* File port: the table-driven INI reader (fsa_read_ini, see fsa_files.h):
 * libinih underneath, the port's error reporting (fsa_lines.h) on top. */
#include "fsa_files.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include <ini.h>

#include "fsa_lines.h"

/* A table-driven INI reader (libinih underneath): every key of the table
 * belongs to one section; unknown sections and keys, duplicates, values
 * that do not parse and missing required keys are errors with the line. */

#define INI_MAX_KEYS 64

typedef struct ini_ctx {
    FILE *f;
    int line;                   /* lines handed to inih so far */
    const fsa_ini_key *keys;
    int n_keys;
    int key_line[INI_MAX_KEYS]; /* 0 = key not given */
    fsa_file_error *err;
    int failed;                 /* the first error is kept */
} ini_ctx;

/* Record an error at the current line unless one is already recorded.
 * Returns 0, which is also what tells inih a handler failed. */
static int ini_fail(ini_ctx *c, const char *fmt, ...)
{
    va_list ap;
    if (!c->failed) {
        va_start(ap, fmt);
        fsa_file_verr(c->err, FSA_FILE_E_INPUT, c->line, fmt, ap);
        va_end(ap);
        c->failed = 1;
    }
    return 0;
}

static int ini_known_section(const ini_ctx *c, const char *s, size_t len)
{
    int k;
    for (k = 0; k < c->n_keys; ++k) {
        if (strlen(c->keys[k].section) == len && strncmp(c->keys[k].section, s, len) == 0) {
            return 1;
        }
    }
    return 0;
}

/* A "[name]" line naming no section of the table is an error. Checked on
 * the raw line because inih reports sections only through their keys. */
static void ini_check_section(ini_ctx *c, const char *s)
{
    const char *end;
    while (isspace((unsigned char)*s)) {
        ++s;
    }
    if (*s != '[' || (end = strchr(s, ']')) == NULL) {
        return; /* not a section; inih reports a malformed one */
    }
    if (!ini_known_section(c, s + 1, (size_t)(end - s - 1))) {
        ini_fail(c, "unknown section [%.*s]", (int)(end - s - 1 > 40 ? 40 : end - s - 1), s + 1);
    }
}

/* fgets-style reader for ini_parse_stream. It counts lines, because the
 * packaged libinih is built without INI_HANDLER_LINENO and the handler
 * needs the line of each key; and it refuses lines that do not fit inih's
 * buffer, which inih would otherwise split silently into two lines. */
static char *ini_read(char *str, int num, void *stream)
{
    ini_ctx *c = stream;
    size_t len;
    if (fgets(str, num, c->f) == NULL) {
        return NULL;
    }
    c->line++;
    len = strlen(str);
    if (len > 0 && str[len - 1] != '\n' && !feof(c->f)) {
        ini_fail(c, "line longer than %d characters", num - 2);
        return NULL;
    }
    ini_check_section(c, str);
    return str;
}

static int ini_key_index(const ini_ctx *c, const char *section, const char *name)
{
    int k;
    for (k = 0; k < c->n_keys; ++k) {
        if (strcmp(section, c->keys[k].section) == 0 && strcmp(name, c->keys[k].name) == 0) {
            return k;
        }
    }
    return -1;
}

/* Store one value by the key's type; 0 if it does not parse. */
static int ini_store(const fsa_ini_key *key, const char *value)
{
    double x;
    switch (key->type) {
    case FSA_INI_DOUBLE:
        if (!fsa_parse_finite(value, &x)) {
            return 0;
        }
        *(double *)key->dst = x;
        return 1;
    case FSA_INI_INT:
        if (!fsa_parse_finite(value, &x) || x != floor(x) || fabs(x) > 2147483647.0) {
            return 0;
        }
        *(int *)key->dst = (int)x;
        return 1;
    default:
        if (strlen(value) >= key->dst_size) {
            return 0;
        }
        memcpy(key->dst, value, strlen(value) + 1);
        return 1;
    }
}

static const char *ini_type_name(fsa_ini_type t)
{
    return t == FSA_INI_DOUBLE ? "a finite number" : t == FSA_INI_INT ? "an integer" : "a short string";
}

static int ini_on_key(void *user, const char *section, const char *name, const char *value)
{
    ini_ctx *c = user;
    int k = ini_key_index(c, section, name);
    if (!ini_known_section(c, section, strlen(section))) {
        for (k = 0; k < c->n_keys; ++k) { /* name the section it belongs in */
            if (strcmp(name, c->keys[k].name) == 0) {
                return ini_fail(c, "key '%.40s' outside section [%s]", name, c->keys[k].section);
            }
        }
        return ini_fail(c, "key '%.40s' outside a known section", name);
    }
    if (k < 0) {
        return ini_fail(c, "unknown key '%.40s' in [%.40s]", name, section);
    }
    if (c->key_line[k] != 0) {
        return ini_fail(c, "duplicate key '%s' (first on line %d)", name, c->key_line[k]);
    }
    if (!ini_store(&c->keys[k], value)) {
        return ini_fail(c, "%s: '%.40s' is not %s", name, value, ini_type_name(c->keys[k].type));
    }
    c->key_line[k] = c->line;
    return 1;
}

fsa_file_status fsa_read_ini(const char *path, const fsa_ini_key *keys, int n_keys,
                             int *key_line, fsa_file_error *err)
{
    ini_ctx c;
    fsa_file_status st;
    int r, k;
    fsa_file_err_begin(err, path);
    memset(&c, 0, sizeof c);
    if (n_keys < 1 || n_keys > INI_MAX_KEYS) {
        return fsa_file_bad(err, 0, "internal: %d keys in the INI table", n_keys);
    }
    c.err = err;
    c.keys = keys;
    c.n_keys = n_keys;
    if ((st = fsa_file_open(path, &c.f, err)) != FSA_FILE_OK) {
        return st;
    }
    r = ini_parse_stream(ini_read, &c, ini_on_key, &c);
    if (ferror(c.f) && !c.failed) {
        st = fsa_file_bad(err, c.line, "read error: %s", strerror(errno));
    } else if (c.failed) {
        st = FSA_FILE_E_INPUT;
    } else if (r > 0) {
        st = fsa_file_bad(err, r, "syntax error: expected 'key = value' or '[section]'");
    } else if (r < 0) {
        st = fsa_file_nomem(err); /* inih's only other failure: its line buffer */
    }
    fclose(c.f);
    for (k = 0; st == FSA_FILE_OK && k < n_keys; ++k) {
        if (keys[k].required && c.key_line[k] == 0) {
            st = fsa_file_bad(err, 0, "missing key '%s' in [%s]", keys[k].name, keys[k].section);
        }
    }
    if (key_line != NULL) {
        memcpy(key_line, c.key_line, sizeof(int) * (size_t)n_keys);
    }
    return st;
}
