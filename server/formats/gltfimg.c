#include "formats/gltfimg.h"

#include "formats/jpegcheck.h"
#include "formats/pngcheck.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int refuse(struct gltf_fault *f, int rc, const char *field, const char *fmt, ...)
{
    va_list ap;

    snprintf(f->field, sizeof(f->field), "%s", field);
    va_start(ap, fmt);
    vsnprintf(f->message, sizeof(f->message), fmt, ap);
    va_end(ap);
    return rc;
}

/* An integer member as an index into root's array `arr`, or -1 when the
 * member is absent; -2 when it names nothing there. */
static long index_into(const json_t *root, const char *arr, const json_t *obj, const char *key)
{
    const json_t *v = json_object_get(obj, key);
    json_int_t i;

    if (!v)
        return -1;
    if (!json_is_integer(v) || (i = json_integer_value(v)) < 0 ||
        (size_t)i >= json_array_size(json_object_get(root, arr)))
        return -2;
    return (long)i;
}

int gltfimg_source(const json_t *root, const json_t *prim, long *image, long *view,
                   struct gltf_fault *fault)
{
    long mat = index_into(root, "materials", prim, "material"), tex, src;
    const json_t *bct, *texture, *img;
    char field[96];

    *image = *view = -1;
    if (mat == -2)
        return refuse(fault, -EINVAL, "material", "a primitive names a material the file does not have");
    if (mat < 0)
        return 0;
    bct = json_object_get(json_object_get(json_array_get(json_object_get(root, "materials"), (size_t)mat),
                                          "pbrMetallicRoughness"),
                          "baseColorTexture");
    if (!bct)
        return 0;
    snprintf(field, sizeof(field), "materials[%ld].pbrMetallicRoughness.baseColorTexture", mat);
    tex = index_into(root, "textures", bct, "index");
    if (tex < 0)
        return refuse(fault, -EINVAL, field, "names no texture of the file");
    if (json_object_get(bct, "texCoord") && json_integer_value(json_object_get(bct, "texCoord")) != 0) {
        snprintf(field + strlen(field), sizeof(field) - strlen(field), ".texCoord");
        return refuse(fault, -EINVAL, field, "samples another set than TEXCOORD_0, the one that is kept");
    }
    texture = json_array_get(json_object_get(root, "textures"), (size_t)tex);
    snprintf(field, sizeof(field), "textures[%ld].source", tex);
    src = index_into(root, "images", texture, "source");
    if (src < 0)
        return refuse(fault, -EINVAL, field, "names no PNG or JPEG image of the file (KTX2, WebP and "
                      "other kinds are not read)");
    img = json_array_get(json_object_get(root, "images"), (size_t)src);
    snprintf(field, sizeof(field), "images[%ld]", src);
    *image = src;
    if (json_object_get(img, "bufferView")) {
        *view = index_into(root, "bufferViews", img, "bufferView");
        if (*view < 0)
            return refuse(fault, -EINVAL, field, "names a bufferView the file does not have");
        return 0;
    }
    if (!json_is_string(json_object_get(img, "uri")))
        return refuse(fault, -EINVAL, field, "has neither a bufferView nor a uri");
    if (strncmp(json_string_value(json_object_get(img, "uri")), "data:", 5) != 0) {
        snprintf(field + strlen(field), sizeof(field) - strlen(field), ".uri");
        return refuse(fault, -EINVAL, field, "is an outside file, which an upload cannot carry; embed "
                      "the image in the GLB");
    }
    return 0;
}

static int b64_value(unsigned char c)
{
    if (c >= 'A' && c <= 'Z')
        return c - 'A';
    if (c >= 'a' && c <= 'z')
        return c - 'a' + 26;
    if (c >= '0' && c <= '9')
        return c - '0' + 52;
    return c == '+' ? 62 : c == '/' ? 63 : -1;
}

/* The bytes of a base64 data URI ("data:MIME;base64,DATA"), at most max.
 * On success *out is malloc'd, owned by the caller. Returns 0, -EINVAL
 * (not base64), -EFBIG or -ENOMEM. */
static int data_uri(const char *uri, size_t max, uint8_t **out, size_t *len)
{
    const char *comma = strchr(uri, ','), *p;
    uint32_t acc = 0;
    int bits = 0;
    size_t n = 0;

    *out = NULL;
    if (!comma || comma - uri < 7 || strncmp(comma - 7, ";base64", 7) != 0)
        return -EINVAL;
    p = comma + 1;
    if (strlen(p) / 4 * 3 > max + 3)
        return -EFBIG;
    *out = malloc(strlen(p) / 4 * 3 + 3);
    if (!*out)
        return -ENOMEM;
    for (; *p && *p != '='; p++) {
        int v = b64_value((unsigned char)*p);

        if (v < 0) {
            free(*out);
            *out = NULL;
            return -EINVAL;
        }
        acc = acc << 6 | (uint32_t)v;
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            (*out)[n++] = (uint8_t)(acc >> bits);
        }
    }
    while (*p == '=')
        p++;
    if (*p || n > max) {
        free(*out);
        *out = NULL;
        return *p ? -EINVAL : -EFBIG;
    }
    *len = n;
    return 0;
}

static uint32_t be16(const uint8_t *p)
{
    return (uint32_t)p[0] << 8 | p[1];
}


/* The width and height a JPEG's frame header (SOFn) gives, walking the
 * marker segments before the scan. Returns 0 or -EINVAL. */
static int jpeg_size(const uint8_t *b, size_t n, uint32_t *w, uint32_t *h)
{
    size_t at = 2;

    while (at + 4 <= n) {
        uint8_t m;

        if (b[at] != 0xFF)
            return -EINVAL;
        m = b[at + 1];
        if (m == 0xFF) { /* fill byte */
            at++;
            continue;
        }
        if (m == 0x01 || (m >= 0xD0 && m <= 0xD7)) { /* no length */
            at += 2;
            continue;
        }
        if (m == 0xD9 || m == 0xDA) /* end, or the scan before a frame */
            return -EINVAL;
        if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
            if (at + 9 > n)
                return -EINVAL;
            *h = be16(b + at + 5);
            *w = be16(b + at + 7);
            return 0;
        }
        at += 2 + be16(b + at + 2);
    }
    return -EINVAL;
}

/* The kind and size of an image's bytes (from its header). Returns 0 or -EINVAL. */
static int sniff(const uint8_t *b, size_t n, const char **mime, uint32_t *w, uint32_t *h)
{
    if (pngcheck_size(b, n, w, h) == 0) {
        *mime = "image/png";
        return 0;
    }
    if (n >= 4 && b[0] == 0xFF && b[1] == 0xD8 && jpeg_size(b, n, w, h) == 0) {
        *mime = "image/jpeg";
        return 0;
    }
    return -EINVAL;
}

int gltfimg_read(const json_t *root, long image, const uint8_t *bytes, size_t len,
                 struct mesh_image *out, struct gltf_fault *fault)
{
    const json_t *img = json_array_get(json_object_get(root, "images"), (size_t)image);
    const char *declared = json_string_value(json_object_get(img, "mimeType")), *mime = NULL, *why;
    char jwhy[JPEGCHECK_WHY_MAX];
    uint8_t *own = NULL;
    uint32_t w = 0, h = 0;
    char field[64];
    int rc;

    memset(out, 0, sizeof(*out));
    snprintf(field, sizeof(field), "images[%ld]", image);
    if (!bytes) {
        snprintf(field + strlen(field), sizeof(field) - strlen(field), ".uri");
        rc = data_uri(json_string_value(json_object_get(img, "uri")), GLTFIMG_MAX_BYTES, &own, &len);
        if (rc == -EINVAL)
            return refuse(fault, rc, field, "is not a base64 data URI");
        if (rc == -EFBIG)
            return refuse(fault, rc, field, "is larger than %u MiB", GLTFIMG_MAX_BYTES >> 20);
        if (rc < 0)
            return rc;
        bytes = own;
    }
    if (len > GLTFIMG_MAX_BYTES) {
        rc = refuse(fault, -EFBIG, field, "is larger than %u MiB", GLTFIMG_MAX_BYTES >> 20);
    } else if (sniff(bytes, len, &mime, &w, &h) < 0) {
        rc = refuse(fault, -EINVAL, field, "is not a PNG or JPEG image (only those are kept)");
    } else if (declared && strcmp(declared, mime) != 0) {
        snprintf(field, sizeof(field), "images[%ld].mimeType", image);
        rc = refuse(fault, -EINVAL, field, "says %.40s, but the bytes are %s", declared, mime);
    } else if (w == 0 || h == 0 || w > GLTFIMG_MAX_SIDE || h > GLTFIMG_MAX_SIDE) {
        rc = refuse(fault, w && h ? -EFBIG : -EINVAL, field, "is %ux%u pixels; 1 to %u a side are drawn",
                    w, h, GLTFIMG_MAX_SIDE);
    } else if (strcmp(mime, "image/png") == 0 && (rc = pngcheck(bytes, len, &why)) < 0) {
        if (rc == -EINVAL)
            rc = refuse(fault, rc, field, "is not a whole PNG: it %s", why);
    } else if (strcmp(mime, "image/jpeg") == 0 && (rc = jpegcheck(bytes, len, jwhy)) < 0) {
        if (rc == -EINVAL)
            rc = refuse(fault, rc, field, "is not a whole JPEG: it %s", jwhy);
    } else {
        out->data = own ? own : malloc(len ? len : 1);
        rc = out->data ? 0 : -ENOMEM;
    }
    if (rc < 0) {
        free(own);
        return rc;
    }
    if (!own)
        memcpy(out->data, bytes, len);
    snprintf(out->mime, sizeof(out->mime), "%s", mime);
    out->len = (uint32_t)len;
    return 0;
}
