#include "formats/moptdec.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include <meshoptimizer.h>

/* A member that is an integer from 0 to max, or -1. */
static long long member(const json_t *obj, const char *key, long long def, long long max)
{
    const json_t *v = json_object_get(obj, key);

    if (!v)
        return def;
    if (!json_is_integer(v) || json_integer_value(v) < 0 || json_integer_value(v) > max)
        return -1;
    return json_integer_value(v);
}

/* The filter after the vertex codec; its stride rules are the library's. */
static int unfilter(const char *filter, uint8_t *data, size_t count, size_t stride, const char **why)
{
    if (!filter || strcmp(filter, "NONE") == 0)
        return 0;
    if (strcmp(filter, "OCTAHEDRAL") == 0 && (stride == 4 || stride == 8))
        meshopt_decodeFilterOct(data, count, stride);
    else if (strcmp(filter, "QUATERNION") == 0 && stride == 8)
        meshopt_decodeFilterQuat(data, count, stride);
    else if (strcmp(filter, "EXPONENTIAL") == 0 && stride % 4 == 0)
        meshopt_decodeFilterExp(data, count, stride);
    else {
        *why = "its filter is not NONE, OCTAHEDRAL, QUATERNION or EXPONENTIAL with that byteStride";
        return -EINVAL;
    }
    return 0;
}

int moptdec_view(const json_t *ext, const uint8_t *bin, size_t binlen, uint8_t **out, size_t *len,
                 const char **why)
{
    long long buffer = member(ext, "buffer", -1, 0), off = member(ext, "byteOffset", 0, (long long)binlen);
    long long n = member(ext, "byteLength", -1, (long long)binlen);
    long long stride = member(ext, "byteStride", -1, 256), count = member(ext, "count", -1, MOPTDEC_MAX_BYTES);
    const char *mode = json_string_value(json_object_get(ext, "mode"));
    const json_t *filter = json_object_get(ext, "filter");
    int attributes = mode && strcmp(mode, "ATTRIBUTES") == 0;
    int indices = mode && (strcmp(mode, "TRIANGLES") == 0 || strcmp(mode, "INDICES") == 0);
    uint8_t *data;
    int rc;

    *out = NULL;
    if (buffer != 0 || !bin || off < 0 || n < 0 || n > (long long)binlen - off) {
        *why = "its compressed bytes are not within the GLB's BIN chunk (buffer 0)";
        return -EINVAL;
    }
    if (stride <= 0 || count < 0 || (!attributes && !indices) || (filter && !json_is_string(filter)) ||
        (attributes && stride % 4 != 0) || (indices && stride != 2 && stride != 4) ||
        (mode && strcmp(mode, "TRIANGLES") == 0 && count % 3 != 0)) {
        *why = "its mode, count or byteStride is not one the codec takes";
        return -EINVAL;
    }
    if ((unsigned long long)count * (unsigned long long)stride > MOPTDEC_MAX_BYTES) {
        *why = "it decodes to more than 64 MiB";
        return -EFBIG;
    }
    data = malloc(count > 0 ? (size_t)(count * stride) : 1);
    if (!data)
        return -ENOMEM;
    if (attributes)
        rc = meshopt_decodeVertexBuffer(data, (size_t)count, (size_t)stride, bin + off, (size_t)n);
    else if (strcmp(mode, "TRIANGLES") == 0)
        rc = meshopt_decodeIndexBuffer(data, (size_t)count, (size_t)stride, bin + off, (size_t)n);
    else
        rc = meshopt_decodeIndexSequence(data, (size_t)count, (size_t)stride, bin + off, (size_t)n);
    if (rc != 0) {
        *why = "its compressed bytes do not decode";
        rc = -EINVAL;
    } else if (attributes) {
        rc = unfilter(json_string_value(filter), data, (size_t)count, (size_t)stride, why);
    }
    if (rc < 0) {
        free(data);
        return rc;
    }
    *out = data;
    *len = (size_t)(count * stride);
    return 0;
}
