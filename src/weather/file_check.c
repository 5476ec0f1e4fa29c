/* Cheap structural checks of forecast files before a library parses them
 * (file_check.h). Layouts: netCDF classic format specification (Unidata,
 * "NetCDF File Format Specification", classic, 64-bit offset and CDF-5
 * grammars); GRIB edition 1 (WMO-No. 306 Manual on Codes, FM 92 GRIB,
 * sections 0-5) and edition 2 (FM 92 GRIB2, sections 0-8).
 * SPDX-License-Identifier: MIT */
#include "file_check.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ---- classic netCDF ---------------------------------------------------- */

#define NC_TAG_DIMENSION 0x0A
#define NC_TAG_VARIABLE 0x0B
#define NC_TAG_ATTRIBUTE 0x0C
/* The header bytes examined; a longer header is checked as far as it goes. */
#define CLASSIC_HEAD_MAX ((size_t)4 << 20)

typedef struct hdr {
    const unsigned char *b;
    size_t n, pos;
    uint64_t fsize;
    int short_buf; /* ran past b[n-1] where the file goes on: undecided */
    const char *why; /* what is wrong, NULL while nothing is */
    uint64_t why_at;
} hdr;

static void fail(hdr *h, const char *why)
{
    if (!h->why && !h->short_buf) {
        h->why = why;
        h->why_at = h->pos;
    }
}

static int stopped(const hdr *h)
{
    return h->why != NULL || h->short_buf;
}

/* Past the buffer: damage if the buffer is the whole file, else undecided. */
static void overrun(hdr *h, const char *why)
{
    if (h->n < h->fsize)
        h->short_buf = 1;
    else
        fail(h, why);
}

static uint64_t get_be(hdr *h, int bytes)
{
    if (stopped(h))
        return 0;
    if ((size_t)bytes > h->n - h->pos) {
        overrun(h, "the header ends early");
        return 0;
    }
    uint64_t v = 0;
    for (int i = 0; i < bytes; i++)
        v = (v << 8) | h->b[h->pos++];
    return v;
}

static void skip(hdr *h, uint64_t k)
{
    if (stopped(h))
        return;
    if (k > h->fsize - h->pos) {
        fail(h, "a name or attribute value runs past the end of the file");
        return;
    }
    if (k > h->n - h->pos) {
        overrun(h, "the header ends early");
        return;
    }
    h->pos += (size_t)k;
}

static uint64_t pad4(uint64_t k)
{
    return (k + 3) & ~(uint64_t)3;
}

static int type_size(uint64_t t)
{
    static const int sz[12] = {0, 1, 1, 2, 4, 4, 8, 1, 2, 4, 8, 8};
    return t < 12 ? sz[t] : 0;
}

/* a * b, saturating at UINT64_MAX */
static uint64_t mul_sat(uint64_t a, uint64_t b)
{
    uint64_t r;
    return __builtin_mul_overflow(a, b, &r) ? UINT64_MAX : r;
}

static uint64_t add_sat(uint64_t a, uint64_t b)
{
    uint64_t r;
    return __builtin_add_overflow(a, b, &r) ? UINT64_MAX : r;
}

/* A list's tag and count: ABSENT (0, 0) or the expected tag; count entries
 * of at least min_entry bytes each must fit in the rest of the file. */
static uint64_t list_head(hdr *h, int nb, uint64_t want_tag, uint64_t min_entry, const char *what)
{
    uint64_t tag = get_be(h, 4), count = get_be(h, nb);
    if (stopped(h))
        return 0;
    if (tag == 0 && count == 0)
        return 0;
    if (tag != want_tag) {
        fail(h, what[0] == 'd'   ? "the dimension list has a wrong tag"
                : what[0] == 'v' ? "the variable list has a wrong tag"
                                 : "an attribute list has a wrong tag");
        return 0;
    }
    if (count > (h->fsize - h->pos) / min_entry) {
        fail(h, what[0] == 'd'   ? "it claims more dimensions than the file could hold"
                : what[0] == 'v' ? "it claims more variables than the file could hold"
                                 : "it claims more attributes than the file could hold");
        return 0;
    }
    return count;
}

/* name: length, then the padded bytes; netCDF names are never empty */
static void skip_name(hdr *h, int nb)
{
    uint64_t len = get_be(h, nb);
    if (stopped(h))
        return;
    if (len == 0) {
        fail(h, "a name is empty");
        return;
    }
    skip(h, pad4(len));
}

static void skip_atts(hdr *h, int nb)
{
    /* name length + name (>= 4) + type + count */
    uint64_t na = list_head(h, nb, NC_TAG_ATTRIBUTE, (uint64_t)(2 * nb + 8), "attributes");
    for (uint64_t a = 0; a < na && !stopped(h); a++) {
        skip_name(h, nb);
        int ts = type_size(get_be(h, 4));
        uint64_t ne = get_be(h, nb);
        if (stopped(h))
            return;
        if (ts == 0) {
            fail(h, "an attribute has an unknown type");
            return;
        }
        skip(h, pad4(mul_sat(ne, (uint64_t)ts)));
    }
}

int zm_check_netcdf_classic_bytes(const char *path, const unsigned char *b, size_t n,
                                  uint64_t fsize, zm_error *err)
{
    if (n < 4 || memcmp(b, "CDF", 3) != 0 || (b[3] != 1 && b[3] != 2 && b[3] != 5))
        return ZM_OK;
    if (n > fsize)
        n = (size_t)fsize;
    int ver = b[3];
    int nb = ver == 5 ? 8 : 4, ob = ver == 1 ? 4 : 8;
    hdr h = {b, n, 4, fsize, 0, NULL, 0};
    uint64_t numrecs = get_be(&h, nb);
    int streaming = numrecs == (nb == 4 ? 0xFFFFFFFFu : UINT64_MAX);
    /* dimension: name (>= nb + 4) + length */
    uint64_t nd = list_head(&h, nb, NC_TAG_DIMENSION, (uint64_t)(2 * nb + 4), "dimensions");
    uint64_t *dl = calloc(nd + 1, sizeof *dl);
    if (!dl)
        return zm_error_set(err, ZM_ENOMEM, "%s: out of memory", path);
    int nrecdims = 0;
    for (uint64_t d = 0; d < nd && !stopped(&h); d++) {
        skip_name(&h, nb);
        dl[d] = get_be(&h, nb);
        nrecdims += !stopped(&h) && dl[d] == 0;
    }
    if (nrecdims > 1)
        fail(&h, "more than one dimension is unlimited");
    skip_atts(&h, nb);
    /* variable: name + ndims + attribute list head + type + vsize + begin */
    uint64_t nv = list_head(&h, nb, NC_TAG_VARIABLE, (uint64_t)(4 * nb + 12 + ob), "variables");
    uint64_t need = 0, recsize = 0, nrecvars = 0, rec_begin_max = 0, rec_last_size = 0;
    for (uint64_t v = 0; v < nv && !stopped(&h); v++) {
        skip_name(&h, nb);
        uint64_t ndims = get_be(&h, nb), size = 1;
        if (!stopped(&h) && ndims > (h.fsize - h.pos) / (uint64_t)nb)
            fail(&h, "a variable claims more dimensions than the file could hold");
        int rec = 0;
        for (uint64_t k = 0; k < ndims && !stopped(&h); k++) {
            uint64_t id = get_be(&h, nb);
            if (stopped(&h))
                break;
            if (id >= nd) {
                fail(&h, "a variable names a dimension that does not exist");
                break;
            }
            if (k == 0 && dl[id] == 0)
                rec = 1;
            else
                size = mul_sat(size, dl[id]);
        }
        skip_atts(&h, nb);
        int ts = type_size(get_be(&h, 4));
        get_be(&h, nb); /* vsize: may be clamped for big variables */
        uint64_t begin = get_be(&h, ob);
        if (stopped(&h))
            break;
        if (ts == 0) {
            fail(&h, "a variable has an unknown type");
            break;
        }
        size = mul_sat(size, (uint64_t)ts);
        if (rec) {
            nrecvars++;
            recsize = add_sat(recsize, pad4(size));
            if (begin >= rec_begin_max) {
                rec_begin_max = begin;
                rec_last_size = size;
            }
        } else if (add_sat(begin, size) > need)
            need = add_sat(begin, size);
    }
    free(dl);
    if (h.why)
        return zm_error_set(err, ZM_EPARSE,
                            "%s: the netCDF header is damaged at byte %llu: %s (%llu bytes in all)",
                            path, (unsigned long long)h.why_at, h.why,
                            (unsigned long long)fsize);
    if (h.short_buf)
        return ZM_OK;
    if (nrecvars == 1)
        recsize = rec_last_size; /* a lone record variable is not padded */
    if (!streaming && numrecs > 0 && nrecvars > 0) {
        uint64_t end = add_sat(add_sat(rec_begin_max, mul_sat(numrecs - 1, recsize)),
                               rec_last_size);
        if (end > need)
            need = end;
    }
    if (need > fsize)
        return zm_error_set(err, ZM_EIO,
                            "%s: file is truncated: %llu bytes, the netCDF header needs %llu", path,
                            (unsigned long long)fsize, (unsigned long long)need);
    return ZM_OK;
}

/* path opened for reading, with its size: ZM_OK, or ZM_EIO with the reason */
static int open_sized(const char *path, FILE **f, uint64_t *size, zm_error *err)
{
    *f = fopen(path, "rb");
    if (!*f)
        return zm_error_set(err, ZM_EIO, "%s: cannot open: %s", path, strerror(errno));
    struct stat sb;
    if (fstat(fileno(*f), &sb) != 0) {
        int e = errno;
        fclose(*f);
        *f = NULL;
        return zm_error_set(err, ZM_EIO, "%s: cannot stat: %s", path, strerror(e));
    }
    *size = (uint64_t)sb.st_size;
    return ZM_OK;
}

int zm_check_netcdf_classic(const char *path, zm_error *err)
{
    FILE *f;
    uint64_t fsize;
    int rc0 = open_sized(path, &f, &fsize, err);
    if (rc0 != ZM_OK)
        return rc0;
    size_t want = fsize < CLASSIC_HEAD_MAX ? (size_t)fsize : CLASSIC_HEAD_MAX;
    unsigned char *b = malloc(want ? want : 1);
    if (!b) {
        fclose(f);
        return zm_error_set(err, ZM_ENOMEM, "%s: out of memory", path);
    }
    size_t got = fread(b, 1, want, f);
    fclose(f);
    int rc = got == want ? zm_check_netcdf_classic_bytes(path, b, got, fsize, err)
                         : zm_error_set(err, ZM_EIO, "%s: cannot read", path);
    free(b);
    return rc;
}

/* ---- GRIB -------------------------------------------------------------- */

/* Bytes of a file or of a buffer, read at an offset. */
typedef struct src {
    FILE *f;
    const unsigned char *b;
    uint64_t size;
} src;

/* n bytes at off into out; 0 if they are not all there */
static int src_read(const src *s, uint64_t off, void *out, size_t n)
{
    if (off > s->size || n > s->size - off)
        return 0;
    if (s->b) {
        memcpy(out, s->b + off, n);
        return 1;
    }
    if (fseeko(s->f, (off_t)off, SEEK_SET) != 0)
        return 0;
    return fread(out, 1, n, s->f) == n;
}

static uint64_t be(const unsigned char *p, int n)
{
    uint64_t v = 0;
    for (int i = 0; i < n; i++)
        v = (v << 8) | p[i];
    return v;
}

/* Offset of the next "GRIB" at or after off, or size if none. */
static uint64_t next_grib(const src *s, uint64_t off)
{
    unsigned char buf[65536];
    while (off + 4 <= s->size) {
        size_t n = s->size - off < sizeof buf ? (size_t)(s->size - off) : sizeof buf;
        if (!src_read(s, off, buf, n))
            return s->size;
        for (size_t k = 0; k + 4 <= n; k++)
            if (buf[k] == 'G' && memcmp(buf + k, "GRIB", 4) == 0)
                return off + k;
        if (n < 4)
            break;
        off += n - 3;
    }
    return s->size;
}

/* GRIB2 sections 1-7 from byte 16 of the message at m (total length len):
 * each at least 5 bytes, numbered 1..7, in an order FM 92 allows (1, then
 * repeats of [2] 3 4 5 6 7, each repeat starting at 2, 3 or 4), ending
 * exactly where "7777" begins. NULL if so, else what is wrong (*at: where). */
static const char *grib2_sections(const src *s, uint64_t m, uint64_t len, uint64_t *at)
{
    uint64_t pos = m + 16, end = m + len - 4;
    int prev = 0;
    while (pos < end) {
        unsigned char h[5];
        *at = pos;
        if (end - pos < 5 || !src_read(s, pos, h, 5))
            return "a section header runs into the end marker";
        uint64_t sl = be(h, 4);
        int num = h[4];
        if (sl < 5 || sl > end - pos)
            return "a section length does not fit in the message";
        int ok = prev == 0   ? num == 1
                 : prev == 7 ? num >= 2 && num <= 4
                 : prev == 1 ? num == 2 || num == 3
                             : num == prev + 1;
        if (!ok)
            return "the sections are out of order";
        prev = num;
        pos += sl;
    }
    *at = pos;
    if (prev != 7)
        return "the message ends before its data section (7)";
    return NULL;
}

/* GRIB1 sections 1-4 after the 8 bytes of section 0: section 1's flag says
 * whether the grid (2) and bitmap (3) sections are present; the four
 * lengths (3 bytes each) must add up to the message less sections 0 and 5. */
static const char *grib1_sections(const src *s, uint64_t m, uint64_t len, uint64_t *at)
{
    unsigned char h[8];
    uint64_t pos = m + 8, end = m + len - 4;
    *at = pos;
    if (!src_read(s, pos, h, 8) || end - pos < 8)
        return "section 1 does not fit in the message";
    uint64_t l1 = be(h, 3);
    int flag = h[7];
    if (l1 < 8 || l1 > end - pos)
        return "section 1's length does not fit in the message";
    pos += l1;
    int present[3] = {(flag & 0x80) != 0, (flag & 0x40) != 0, 1};
    for (int k = 0; k < 3; k++) {
        if (!present[k])
            continue;
        *at = pos;
        if (end - pos < 3 || !src_read(s, pos, h, 3))
            return k == 2 ? "the message ends before its data section (4)"
                          : "a section header runs into the end marker";
        uint64_t sl = be(h, 3);
        if (sl < 3 || sl > end - pos)
            return "a section length does not fit in the message";
        pos += sl;
    }
    *at = pos;
    if (pos != end)
        return "the sections do not end where the message's length says";
    return NULL;
}

static int check_grib_src(const char *path, const src *s, zm_error *err)
{
    uint64_t off = next_grib(s, 0);
    long msgno = 0;
    if (off >= s->size)
        return zm_error_set(err, ZM_EPARSE, "%s: no GRIB message found", path);
    while (off < s->size) {
        msgno++;
        unsigned char h[16];
        if (!src_read(s, off, h, 8))
            return zm_error_set(err, ZM_EIO,
                                "%s: GRIB message %ld at byte %llu is truncated (the file ends "
                                "inside its first section)",
                                path, msgno, (unsigned long long)off);
        int ed = h[7];
        uint64_t len;
        int large = 0;
        if (ed == 1) {
            len = be(h + 4, 3);
            /* ecCodes' large GRIB1 messages (over 8 MB) code the length
             * in units of 120 bytes with the top bit set; not checked */
            large = (len & 0x800000) != 0;
        } else if (ed == 2) {
            if (!src_read(s, off, h, 16))
                return zm_error_set(err, ZM_EIO,
                                    "%s: GRIB message %ld at byte %llu is truncated (the file ends "
                                    "inside its first section)",
                                    path, msgno, (unsigned long long)off);
            len = be(h + 8, 8);
        } else
            return zm_error_set(err, ZM_EPARSE,
                                "%s: GRIB message %ld at byte %llu has edition %d (1 or 2 expected)",
                                path, msgno, (unsigned long long)off, ed);
        if (large) {
            off = next_grib(s, off + 8);
            continue;
        }
        if (len < (ed == 1 ? 8u + 8u + 3u + 4u : 16u + 5u + 4u))
            return zm_error_set(err, ZM_EPARSE,
                                "%s: GRIB message %ld at byte %llu claims %llu bytes, too few for "
                                "a message",
                                path, msgno, (unsigned long long)off, (unsigned long long)len);
        if (len > s->size - off)
            return zm_error_set(err, ZM_EIO,
                                "%s: GRIB message %ld at byte %llu is truncated: it claims %llu "
                                "bytes, the file has %llu from there",
                                path, msgno, (unsigned long long)off, (unsigned long long)len,
                                (unsigned long long)(s->size - off));
        unsigned char tail[4];
        if (!src_read(s, off + len - 4, tail, 4) || memcmp(tail, "7777", 4) != 0)
            return zm_error_set(err, ZM_EPARSE,
                                "%s: GRIB message %ld at byte %llu is damaged: no '7777' end "
                                "marker where its length (%llu bytes) ends",
                                path, msgno, (unsigned long long)off, (unsigned long long)len);
        uint64_t at = 0;
        const char *why = ed == 2 ? grib2_sections(s, off, len, &at)
                                  : grib1_sections(s, off, len, &at);
        if (why)
            return zm_error_set(err, ZM_EPARSE,
                                "%s: GRIB message %ld at byte %llu is damaged at byte %llu: %s",
                                path, msgno, (unsigned long long)off, (unsigned long long)at, why);
        off = next_grib(s, off + len);
    }
    return ZM_OK;
}

int zm_check_grib_bytes(const char *path, const unsigned char *b, size_t n, zm_error *err)
{
    src s = {NULL, b, n};
    return check_grib_src(path, &s, err);
}

int zm_check_grib(const char *path, zm_error *err)
{
    FILE *f;
    uint64_t fsize;
    int rc0 = open_sized(path, &f, &fsize, err);
    if (rc0 != ZM_OK)
        return rc0;
    src s = {f, NULL, fsize};
    int rc = check_grib_src(path, &s, err);
    fclose(f);
    return rc;
}
