/* candump log lines: see fsa_candump.h. */
#include "fsa_candump.h"

#include <stdio.h>
#include <string.h>

static const char HEX[] = "0123456789ABCDEF";

int fsa_candump_format(char *buf, size_t n, int64_t t_us, const char *ifname, uint32_t id,
                       const uint8_t *data, int dlc)
{
    char idbuf[9], hex[17];
    size_t ifl;
    int ext, len, i;
    if (buf != NULL && n > 0) {
        buf[0] = '\0';
    }
    if (buf == NULL || ifname == NULL || t_us < 0 || dlc < 0 || dlc > 8 ||
        (dlc > 0 && data == NULL)) {
        return -1;
    }
    ifl = strlen(ifname);
    if (ifl == 0 || ifl >= 16 || strpbrk(ifname, " \t\r\n#()") != NULL) {
        return -1;
    }
    ext = (id & FSA_CANDUMP_EFF) != 0 || (id & ~FSA_CANDUMP_EFF) > 0x7FFu;
    id &= ~FSA_CANDUMP_EFF;
    if (id > 0x1FFFFFFFu) {
        return -1;
    }
    if (ext) {
        sprintf(idbuf, "%08lX", (unsigned long)id);
    } else {
        sprintf(idbuf, "%03lX", (unsigned long)id);
    }
    for (i = 0; i < dlc; ++i) {
        hex[2 * i] = HEX[data[i] >> 4];
        hex[2 * i + 1] = HEX[data[i] & 0x0F];
    }
    hex[2 * dlc] = '\0';
    len = snprintf(buf, n, "(%010lld.%06lld) %s %s#%s\n", (long long)(t_us / 1000000),
                   (long long)(t_us % 1000000), ifname, idbuf, hex);
    if (len < 0 || (size_t)len >= n) {
        buf[0] = '\0';
        return -1;
    }
    return len;
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    return -1;
}

static int is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

int fsa_candump_parse(const char *line, int64_t *t_us, char *ifname, size_t ifn, uint32_t *id,
                      uint8_t data[8], int *dlc)
{
    const char *p = line, *q;
    int64_t sec = 0, frac = 0;
    int nd, nf, v, ndata = 0;
    uint32_t ident = 0;
    uint8_t d[8];
    size_t l;
    if (line == NULL || t_us == NULL || id == NULL || data == NULL || dlc == NULL) {
        return FSA_CANDUMP_MALFORMED;
    }
    while (is_space(*p)) {
        ++p;
    }
    if (*p == '\0' || *p == '#') {
        return FSA_CANDUMP_SKIP;
    }
    /* "(" seconds "." fraction ")" */
    if (*p++ != '(') {
        return FSA_CANDUMP_MALFORMED;
    }
    for (nd = 0; *p >= '0' && *p <= '9'; ++p, ++nd) {
        if (nd >= 15) {
            return FSA_CANDUMP_MALFORMED;
        }
        sec = sec * 10 + (*p - '0');
    }
    if (nd == 0 || *p++ != '.') {
        return FSA_CANDUMP_MALFORMED;
    }
    for (nf = 0; *p >= '0' && *p <= '9'; ++p, ++nf) {
        if (nf >= 9) {
            return FSA_CANDUMP_MALFORMED;
        }
        if (nf < 6) {
            frac = frac * 10 + (*p - '0');
        }
    }
    if (nf == 0 || *p++ != ')') {
        return FSA_CANDUMP_MALFORMED;
    }
    for (; nf < 6; ++nf) {
        frac *= 10;
    }
    if (*p != ' ' && *p != '\t') {
        return FSA_CANDUMP_MALFORMED;
    }
    while (*p == ' ' || *p == '\t') {
        ++p;
    }
    /* interface */
    q = p;
    while (*p != '\0' && !is_space(*p)) {
        ++p;
    }
    l = (size_t)(p - q);
    if (l == 0 || l >= 16 || (*p != ' ' && *p != '\t')) {
        return FSA_CANDUMP_MALFORMED;
    }
    while (*p == ' ' || *p == '\t') {
        ++p;
    }
    /* identifier "#" */
    for (nd = 0; (v = hexval(*p)) >= 0; ++p, ++nd) {
        if (nd >= 8) {
            return FSA_CANDUMP_MALFORMED;
        }
        ident = ident << 4 | (uint32_t)v;
    }
    if ((nd != 3 && nd != 8) || *p++ != '#') {
        return FSA_CANDUMP_MALFORMED;
    }
    if (nd == 3 && ident > 0x7FFu) {
        return FSA_CANDUMP_MALFORMED;
    }
    if (*p == '#' || *p == 'R' || *p == 'r' || (nd == 8 && ident > 0x1FFFFFFFu)) {
        return FSA_CANDUMP_SKIP; /* CAN FD, remote request, error frame */
    }
    /* data: pairs of hex digits (candump -l never writes '.' separators,
     * cansend accepts them: accepted here too) */
    while (*p != '\0' && !is_space(*p)) {
        int hi, lo;
        if (*p == '.') {
            ++p;
            continue;
        }
        hi = hexval(p[0]);
        lo = hi >= 0 ? hexval(p[1]) : -1;
        if (lo < 0 || ndata >= 8) {
            return FSA_CANDUMP_MALFORMED;
        }
        d[ndata++] = (uint8_t)(hi << 4 | lo);
        p += 2;
    }
    /* optional direction (candump -x: " R" / " T"), then end of line */
    while (*p == ' ' || *p == '\t') {
        ++p;
    }
    if ((*p == 'R' || *p == 'T') && (p[1] == '\0' || is_space(p[1]))) {
        ++p;
    }
    while (is_space(*p)) {
        ++p;
    }
    if (*p != '\0') {
        return FSA_CANDUMP_MALFORMED;
    }
    *t_us = sec * 1000000 + frac;
    if (ifname != NULL && ifn > 0) {
        size_t c = l < ifn - 1 ? l : ifn - 1;
        memcpy(ifname, q, c);
        ifname[c] = '\0';
    }
    *id = nd == 8 ? (ident | FSA_CANDUMP_EFF) : ident;
    memset(data, 0, 8);
    memcpy(data, d, (size_t)ndata);
    *dlc = ndata;
    return FSA_CANDUMP_FRAME;
}
