#include "formats/meshopt.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <meshoptimizer.h>

#define UNORM16_MAX 65535
#define WEIGHTS 4

const char *mopt_filter_name(enum mopt_filter f)
{
    switch (f) {
    case MOPT_FILTER_OCTAHEDRAL:
        return "OCTAHEDRAL";
    case MOPT_FILTER_EXPONENTIAL:
        return "EXPONENTIAL";
    default:
        return NULL;
    }
}

/* libmeshoptimizer 0.18 takes a zero component's exponent as 0, which
 * would coarsen every small vector with a zero in it (most morph offsets)
 * to steps of 2^-bits. A zero is therefore handed over as a value far
 * below the vector's step, which rounds back to an exact zero. */
void mopt_exp(const float *v, size_t count, int ncomp, int bits, uint32_t *enc, float *dec)
{
    size_t stride = (size_t)ncomp * sizeof(float);

    for (size_t i = 0; i < count; i++) {
        const float *in = &v[i * (size_t)ncomp];
        float big = 0, vec[4];

        for (int c = 0; c < ncomp; c++)
            big = fmaxf(big, fabsf(in[c]));
        for (int c = 0; c < ncomp; c++)
            vec[c] = in[c] == 0 ? ldexpf(big, -bits - 2) : in[c];
        meshopt_encodeFilterExp(&enc[i * (size_t)ncomp], 1, stride, bits, vec);
    }
    memcpy(dec, enc, count * stride);
    meshopt_decodeFilterExp(dec, count, stride);
}

void mopt_oct8(const float *nrm, size_t count, int bits, int8_t *out)
{
    /* The encoder reads 4 floats a normal; a block at a time keeps the
     * scratch space on the stack. */
    enum { BLOCK = 256 };
    float quad[4 * BLOCK];

    for (size_t at = 0; at < count; at += BLOCK) {
        size_t n = count - at < BLOCK ? count - at : BLOCK;

        for (size_t i = 0; i < n; i++) {
            memcpy(&quad[4 * i], &nrm[3 * (at + i)], 3 * sizeof(float));
            quad[4 * i + 3] = 1.0f;
        }
        meshopt_encodeFilterOct(out + 4 * at, n, 4, bits, quad);
    }
}

static float clamp01(float x)
{
    return x < 0 ? 0 : x > 1 ? 1 : x;
}

void mopt_unorm16(const float *v, size_t n, uint16_t *out)
{
    for (size_t i = 0; i < n; i++)
        out[i] = (uint16_t)lrintf(clamp01(v[i]) * UNORM16_MAX);
}

void mopt_rgb8(const float *rgb, size_t count, uint8_t *out)
{
    for (size_t v = 0; v < count; v++) {
        for (int c = 0; c < 3; c++)
            out[4 * v + c] = (uint8_t)lrintf(clamp01(rgb[3 * v + c]) * 255);
        out[4 * v + 3] = 255;
    }
}

void mopt_weights16(const float *w, const uint8_t *joints, size_t count, uint16_t *wout,
                    uint8_t *jout)
{
    for (size_t v = 0; v < count; v++) {
        const float *in = &w[WEIGHTS * v];
        uint16_t *q = &wout[WEIGHTS * v];
        long sum = 0;
        int top = 0;

        for (int k = 0; k < WEIGHTS; k++) {
            q[k] = (uint16_t)lrintf(clamp01(in[k]) * UNORM16_MAX);
            sum += q[k];
            if (in[k] > in[top])
                top = k;
        }
        q[top] = (uint16_t)(q[top] + (UNORM16_MAX - sum));
        for (int k = 0; k < WEIGHTS; k++)
            jout[WEIGHTS * v + k] = q[k] ? joints[WEIGHTS * v + k] : 0;
    }
}

/* Hands the n encoded bytes in buf to the caller; the codecs return 0
 * only when the buffer was too small, which their bounds rule out. */
static int handed(uint8_t *buf, size_t n, uint8_t **out, size_t *len)
{
    if (n == 0) {
        free(buf);
        return -EINVAL;
    }
    *out = buf;
    *len = n;
    return 0;
}

int mopt_attributes(const void *elems, size_t count, size_t stride, uint8_t **out, size_t *len)
{
    size_t cap, n;
    uint8_t *buf;

    if (stride == 0 || stride % 4 || stride > 256)
        return -EINVAL;
    cap = meshopt_encodeVertexBufferBound(count, stride);
    buf = malloc(cap);
    if (!buf)
        return -ENOMEM;
    n = meshopt_encodeVertexBuffer(buf, cap, elems, count, stride);
    return handed(buf, n, out, len);
}

int mopt_triangles(const uint32_t *idx, size_t count, size_t nverts, uint8_t **out, size_t *len)
{
    size_t cap, n;
    uint8_t *buf;

    if (count % 3)
        return -EINVAL;
    for (size_t i = 0; i < count; i++)
        if (idx[i] >= nverts)
            return -EINVAL;
    cap = meshopt_encodeIndexBufferBound(count, nverts);
    buf = malloc(cap);
    if (!buf)
        return -ENOMEM;
    n = meshopt_encodeIndexBuffer(buf, cap, idx, count);
    return handed(buf, n, out, len);
}
