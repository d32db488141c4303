/* libFuzzer target: the INI readers (ports/file fsa_read_vehicle_ini,
 * fsa_read_ini with a table of every value type, and the daemon config of
 * ports/lcm). The first input byte picks the reader, the rest is the file.
 * Properties: no crash or leak; a vehicle read as OK passes
 * fsa_vehicle_validate; table values are written only on their type (a
 * double key holds a finite number, a string is NUL-terminated within its
 * buffer); on failure a message; the daemon config read as OK gives a
 * node config that fsa_lcm_node_init accepts. */
#include "fuzz_util.h"

#include "fsa_daemon_config.h"
#include "fsa_files.h"

static fsa_lcm_node node; /* large: not on the stack */

static void table(const char *name)
{
    double d1 = 1.5, d2 = -2.0;
    int i1 = 7;
    char s1[8];
    fsa_ini_key keys[4];
    int line[4];
    fsa_file_error err;
    fsa_file_status st;
    memset(s1, 'x', sizeof s1);
    s1[sizeof s1 - 1] = '\0';
    keys[0] = (fsa_ini_key){"a", "d1", FSA_INI_DOUBLE, &d1, sizeof d1, 1};
    keys[1] = (fsa_ini_key){"a", "i1", FSA_INI_INT, &i1, sizeof i1, 0};
    keys[2] = (fsa_ini_key){"b", "s1", FSA_INI_STRING, s1, sizeof s1, 0};
    keys[3] = (fsa_ini_key){"b", "d2", FSA_INI_DOUBLE, &d2, sizeof d2, 0};
    st = fsa_read_ini(name, keys, 4, line, &err);
    FUZZ_CHECK(memchr(s1, '\0', sizeof s1) != NULL);
    if (st == FSA_FILE_OK) {
        FUZZ_CHECK(isfinite(d1) && isfinite(d2));
        FUZZ_CHECK(line[0] > 0);
    } else {
        FUZZ_CHECK(err.msg[0] != '\0');
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char name[64];
    fsa_file_error err;
    fsa_file_status st;
    int fd;
    uint8_t which;
    if (size < 1) {
        return 0;
    }
    which = data[0] % 3;
    fd = fuzz_memfile(data + 1, size - 1, name);
    if (fd < 0) {
        return 0;
    }
    if (which == 0) {
        fsa_vehicle v;
        st = fsa_read_vehicle_ini(name, &v, &err);
        if (st == FSA_FILE_OK) {
            FUZZ_CHECK(fsa_vehicle_validate(&v) == FSA_OK);
        } else {
            FUZZ_CHECK(err.msg[0] != '\0');
        }
    } else if (which == 1) {
        table(name);
    } else {
        fsa_daemon_config c;
        st = fsa_daemon_config_read(name, &c, &err);
        if (st == FSA_FILE_OK) {
            FUZZ_CHECK(fsa_vehicle_validate(&c.node.gov.vehicle) == FSA_OK);
            FUZZ_CHECK(fsa_governor_config_check(&c.node.gov) == FSA_OK);
            FUZZ_CHECK(fsa_lcm_node_init(&node, &c.node) == FSA_OK);
            FUZZ_CHECK(memchr(c.lcm_url, '\0', sizeof c.lcm_url) != NULL);
        } else {
            FUZZ_CHECK(err.msg[0] != '\0');
        }
    }
    close(fd);
    return 0;
}
