/* Direct reading of netCDF-4 variables from their compressed chunks
 * (nc4_direct.h).
 *
 * netCDF-4 stores a root-group variable as the HDF5 dataset of its name
 * (Unidata, "NetCDF-4 format", netCDF-C documentation: file_format_
 * specifications; a variable named like a dimension but not its coordinate
 * is stored under another name, which this reader does not find and leaves
 * to netCDF). HDF5 stores every chunk whole, edge chunks padded to the
 * chunk's size, each passed through the dataset's filter pipeline in order
 * when written: shuffle (HDF5 filter 2: byte k of every element together,
 * element size in its first client value) and then deflate (filter 1: a
 * zlib stream, RFC 1950). A chunk's filter mask has bit i set where filter
 * i was skipped for it. Reading reverses the pipeline.
 * SPDX-License-Identifier: MIT */
#include "nc4_direct.h"

#include <hdf5.h>
#include <libdeflate.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define ND_MAX 8
/* A chunk above this many bytes is left to netCDF (a bound on the scratch
 * buffers, far beyond forecasts' chunks of a few MB). */
#define CHUNK_BYTES_MAX ((size_t)256 << 20)

struct zm_nc4_direct {
    hid_t file;
};

/* HDF5 prints its error stack by default; the library prints nothing, and a
 * failure here only sends the read to netCDF. */
typedef struct quiet {
    H5E_auto2_t func;
    void *data;
} quiet;

static void quiet_on(quiet *q)
{
    q->func = NULL;
    q->data = NULL;
    H5Eget_auto2(H5E_DEFAULT, &q->func, &q->data);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

static void quiet_off(const quiet *q)
{
    H5Eset_auto2(H5E_DEFAULT, q->func, q->data);
}

zm_nc4_direct *zm_nc4_direct_open(const char *path)
{
#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
    (void)path;
    return NULL; /* the chunks' floats would need swapping: netCDF does it */
#else
    quiet q;
    quiet_on(&q);
    zm_nc4_direct *d = NULL;
    if (H5Fis_hdf5(path) > 0) {
        hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
        if (f >= 0) {
            d = malloc(sizeof *d);
            if (d)
                d->file = f;
            else
                H5Fclose(f);
        }
    }
    quiet_off(&q);
    return d;
#endif
}

void zm_nc4_direct_close(zm_nc4_direct *d)
{
    if (!d)
        return;
    quiet q;
    quiet_on(&q);
    H5Fclose(d->file);
    quiet_off(&q);
    free(d);
}

/* The pipeline this reader takes: shuffle (of es-byte elements) and deflate,
 * each at most once, shuffle first. Sets the filters' indices (-1 absent). */
static int pipeline_ok(hid_t dcpl, size_t es, int *i_shuffle, int *i_deflate)
{
    *i_shuffle = *i_deflate = -1;
    int nf = H5Pget_nfilters(dcpl);
    if (nf < 0 || nf > 2)
        return 0;
    for (int i = 0; i < nf; i++) {
        unsigned flags = 0, cd[8], fconf = 0;
        size_t ncd = 8;
        char fname[64];
        H5Z_filter_t id =
            H5Pget_filter2(dcpl, (unsigned)i, &flags, &ncd, cd, sizeof fname, fname, &fconf);
        if (id == H5Z_FILTER_SHUFFLE && *i_shuffle < 0 && *i_deflate < 0) {
            if (ncd >= 1 && cd[0] != es)
                return 0;
            *i_shuffle = i;
        } else if (id == H5Z_FILTER_DEFLATE && *i_deflate < 0) {
            *i_deflate = i;
        } else {
            return 0;
        }
    }
    return 1;
}

/* HDF5's shuffle reversed for elements of es bytes: byte b of element i
 * is at in[b n + i]. */
static void unshuffle(const unsigned char *in, size_t n, size_t es, unsigned char *out)
{
    if (es == 4) { /* floats, the common case, written out */
        const unsigned char *b0 = in, *b1 = in + n, *b2 = in + 2 * n, *b3 = in + 3 * n;
        for (size_t i = 0; i < n; i++) {
            out[4 * i] = b0[i];
            out[4 * i + 1] = b1[i];
            out[4 * i + 2] = b2[i];
            out[4 * i + 3] = b3[i];
        }
        return;
    }
    for (size_t b = 0; b < es; b++)
        for (size_t i = 0; i < n; i++)
            out[es * i + b] = in[b * n + i];
}

typedef struct chunk {
    hsize_t off[ND_MAX]; /* first element of the chunk in the dataset */
    unsigned char *raw;
    size_t nraw;
    uint32_t mask; /* filters skipped */
} chunk;

/* The element types taken, little-endian: stored (in the file) and wanted
 * (out); every conversion to double is exact, as nc_get_vara_double's. */
typedef enum etype { E_F32, E_F64, E_I16, E_I32 } etype;

static size_t esize(etype t)
{
    return t == E_F64 ? 8 : t == E_I16 ? 2 : 4;
}

/* n elements of type t from src (unaligned bytes) as doubles into out. */
static void to_double(const unsigned char *src, etype t, size_t n, double *out)
{
    switch (t) {
    case E_F32:
        for (size_t i = 0; i < n; i++) {
            float v;
            memcpy(&v, src + 4 * i, 4);
            out[i] = (double)v;
        }
        break;
    case E_F64: memcpy(out, src, 8 * n); break;
    case E_I16:
        for (size_t i = 0; i < n; i++) {
            int16_t v;
            memcpy(&v, src + 2 * i, 2);
            out[i] = (double)v;
        }
        break;
    case E_I32:
        for (size_t i = 0; i < n; i++) {
            int32_t v;
            memcpy(&v, src + 4 * i, 4);
            out[i] = (double)v;
        }
        break;
    }
}

/* Copies the part of one decoded chunk (c, dims cdims, elements of type t)
 * that lies in the hyperslab (start, count) into out (C order over count):
 * as they are where want_double is 0 (then t is E_F32), else as doubles. */
static void place(const unsigned char *c, etype t, int want_double, const hsize_t *coff,
                  const hsize_t *cdims, int nd, const size_t *start, const size_t *count, void *out)
{
    const size_t es = esize(t);
    size_t lo[ND_MAX] = {0}, hi[ND_MAX] = {0}; /* intersection, dataset indices [lo, hi) */
    for (int d = 0; d < nd; d++) {
        size_t a = (size_t)coff[d], b = a + (size_t)cdims[d];
        lo[d] = a > start[d] ? a : start[d];
        hi[d] = b < start[d] + count[d] ? b : start[d] + count[d];
        if (lo[d] >= hi[d])
            return;
    }
    size_t run = hi[nd - 1] - lo[nd - 1];
    size_t idx[ND_MAX];
    for (int d = 0; d < nd; d++)
        idx[d] = lo[d];
    for (;;) {
        size_t ci = 0, oi = 0;
        for (int d = 0; d < nd; d++) {
            ci = ci * (size_t)cdims[d] + (idx[d] - (size_t)coff[d]);
            oi = oi * count[d] + (idx[d] - start[d]);
        }
        if (want_double)
            to_double(c + ci * es, t, run, (double *)out + oi);
        else
            memcpy((float *)out + oi, c + ci * es, run * sizeof(float));
        int d = nd - 2;
        while (d >= 0 && ++idx[d] == hi[d]) {
            idx[d] = lo[d];
            d--;
        }
        if (d < 0)
            return;
    }
}

static void free_chunks(chunk *ch, size_t nch)
{
    if (ch)
        for (size_t k = 0; k < nch; k++)
            free(ch[k].raw);
    free(ch);
}

/* The raw chunks covering the hyperslab, *nch of them; NULL where one is
 * not written or cannot be read (or out of memory). */
static chunk *read_raw(hid_t ds, int nd, const hsize_t *cdims, const size_t *start,
                       const size_t *count, size_t *nch)
{
    size_t c0[ND_MAX], nc[ND_MAX], n = 1;
    for (int d = 0; d < nd; d++) {
        c0[d] = start[d] / (size_t)cdims[d];
        nc[d] = (start[d] + count[d] - 1) / (size_t)cdims[d] - c0[d] + 1;
        n *= nc[d];
    }
    chunk *ch = calloc(n, sizeof *ch);
    if (!ch)
        return NULL;
    for (size_t k = 0; k < n; k++) {
        size_t r = k;
        for (int d = nd - 1; d >= 0; d--) {
            ch[k].off[d] = (hsize_t)((c0[d] + r % nc[d]) * (size_t)cdims[d]);
            r /= nc[d];
        }
        hsize_t sz = 0;
        if (H5Dget_chunk_storage_size(ds, ch[k].off, &sz) < 0 || sz == 0 || sz > CHUNK_BYTES_MAX ||
            !(ch[k].raw = malloc((size_t)sz)) ||
            H5Dread_chunk(ds, H5P_DEFAULT, ch[k].off, &ch[k].mask, ch[k].raw) < 0) {
            free_chunks(ch, n);
            return NULL;
        }
        ch[k].nraw = (size_t)sz;
    }
    *nch = n;
    return ch;
}

/* Inflates, unshuffles and places every chunk, on all threads; 0 where a
 * chunk does not decode to its size. */
static int decode_all(const chunk *ch, size_t nch, int nd, const hsize_t *cdims, size_t cbytes,
                      etype t, int want_double, int i_shuffle, int i_deflate, const size_t *start,
                      const size_t *count, void *out)
{
    int bad = 0;
#pragma omp parallel reduction(| : bad)
    {
        struct libdeflate_decompressor *dec = libdeflate_alloc_decompressor();
        unsigned char *s1 = malloc(cbytes), *s2 = malloc(cbytes);
        if (!dec || !s1 || !s2)
            bad = 1;
#pragma omp for schedule(dynamic)
        for (size_t k = 0; k < nch; k++) {
            if (bad)
                continue;
            const unsigned char *p = ch[k].raw;
            size_t n = ch[k].nraw;
            if (i_deflate >= 0 && !(ch[k].mask & (1u << i_deflate))) {
                size_t got = 0;
                if (libdeflate_zlib_decompress(dec, p, n, s1, cbytes, &got) != LIBDEFLATE_SUCCESS ||
                    got != cbytes) {
                    bad = 1;
                    continue;
                }
                p = s1;
                n = got;
            }
            if (n != cbytes) {
                bad = 1;
                continue;
            }
            if (i_shuffle >= 0 && !(ch[k].mask & (1u << i_shuffle))) {
                unsigned char *dst = p == s1 ? s2 : s1;
                unshuffle(p, cbytes / esize(t), esize(t), dst);
                p = dst;
            }
            place(p, t, want_double, ch[k].off, cdims, nd, start, count, out);
        }
        libdeflate_free_decompressor(dec);
        free(s1);
        free(s2);
    }
    return !bad;
}

/* The hyperslab as floats (want_double 0: the dataset must hold floats) or
 * as doubles (floats, doubles, 16- and 32-bit integers). */
static int direct_read(zm_nc4_direct *d, const char *name, int ndims, const size_t *dimlen,
                       const size_t *start, const size_t *count, int want_double, void *out)
{
    if (!d || ndims < 1 || ndims > ND_MAX)
        return 0;
    for (int k = 0; k < ndims; k++)
        if (count[k] == 0 || start[k] + count[k] > dimlen[k])
            return 0;
    quiet q;
    quiet_on(&q);
    int ok = 0;
    hid_t ds = -1, type = -1, space = -1, dcpl = -1;
    chunk *ch = NULL;
    size_t nch = 0;
    ds = H5Dopen2(d->file, name, H5P_DEFAULT);
    if (ds < 0)
        goto out;
    type = H5Dget_type(ds);
    space = H5Dget_space(ds);
    dcpl = H5Dget_create_plist(ds);
    if (type < 0 || space < 0 || dcpl < 0)
        goto out;
    etype t;
    if (H5Tequal(type, H5T_IEEE_F32LE) > 0)
        t = E_F32;
    else if (want_double && H5Tequal(type, H5T_IEEE_F64LE) > 0)
        t = E_F64;
    else if (want_double && H5Tequal(type, H5T_STD_I16LE) > 0)
        t = E_I16;
    else if (want_double && H5Tequal(type, H5T_STD_I32LE) > 0)
        t = E_I32;
    else
        goto out;
    hsize_t dims[ND_MAX], cdims[ND_MAX];
    if (H5Sget_simple_extent_ndims(space) != ndims ||
        H5Sget_simple_extent_dims(space, dims, NULL) != ndims)
        goto out;
    for (int k = 0; k < ndims; k++) /* the dataset is the variable */
        if (dims[k] != (hsize_t)dimlen[k])
            goto out;
    if (H5Pget_layout(dcpl) != H5D_CHUNKED || H5Pget_chunk(dcpl, ndims, cdims) != ndims)
        goto out;
    size_t cbytes = esize(t);
    for (int k = 0; k < ndims; k++) {
        if (cdims[k] == 0 || cbytes > CHUNK_BYTES_MAX / (size_t)cdims[k])
            goto out;
        cbytes *= (size_t)cdims[k];
    }
    int i_shuffle, i_deflate;
    if (!pipeline_ok(dcpl, esize(t), &i_shuffle, &i_deflate))
        goto out;
    ch = read_raw(ds, ndims, cdims, start, count, &nch);
    if (!ch)
        goto out;
    ok = decode_all(ch, nch, ndims, cdims, cbytes, t, want_double, i_shuffle, i_deflate, start,
                    count, out);
out:
    free_chunks(ch, nch);
    if (dcpl >= 0)
        H5Pclose(dcpl);
    if (space >= 0)
        H5Sclose(space);
    if (type >= 0)
        H5Tclose(type);
    if (ds >= 0)
        H5Dclose(ds);
    quiet_off(&q);
    return ok;
}

int zm_nc4_direct_read_float(zm_nc4_direct *d, const char *name, int ndims, const size_t *dimlen,
                             const size_t *start, const size_t *count, float *out)
{
    return direct_read(d, name, ndims, dimlen, start, count, 0, out);
}

int zm_nc4_direct_read_double(zm_nc4_direct *d, const char *name, int ndims, const size_t *dimlen,
                              const size_t *start, const size_t *count, double *out)
{
    return direct_read(d, name, ndims, dimlen, start, count, 1, out);
}
