/* A small JPEG made by libjpeg's own encoder for the tests that need a
 * real one: w x h pixels of a colour gradient (so every block has AC
 * data), baseline or progressive. */
#ifndef ZHEST_TEST_JPEGMAKE_H
#define ZHEST_TEST_JPEGMAKE_H

#include <stdio.h>
#include <stdlib.h>

#include <jpeglib.h>

/* The JPEG's bytes in *out (malloc'd, owned by the caller), their length in *len. */
static void jpegmake(unsigned w, unsigned h, int progressive, unsigned char **out, size_t *len)
{
    struct jpeg_compress_struct c;
    struct jpeg_error_mgr err;
    unsigned long n = 0;
    unsigned char *row = malloc(3 * w);

    *out = NULL;
    c.err = jpeg_std_error(&err);
    jpeg_create_compress(&c);
    jpeg_mem_dest(&c, out, &n);
    c.image_width = w;
    c.image_height = h;
    c.input_components = 3;
    c.in_color_space = JCS_RGB;
    jpeg_set_defaults(&c);
    jpeg_set_quality(&c, 90, TRUE);
    if (progressive)
        jpeg_simple_progression(&c);
    jpeg_start_compress(&c, TRUE);
    while (c.next_scanline < h) {
        for (unsigned x = 0; x < w; x++) {
            row[3 * x] = (unsigned char)(x * 255 / w);
            row[3 * x + 1] = (unsigned char)(c.next_scanline * 255 / h);
            row[3 * x + 2] = (unsigned char)((x ^ c.next_scanline) * 16);
        }
        jpeg_write_scanlines(&c, &row, 1);
    }
    jpeg_finish_compress(&c);
    jpeg_destroy_compress(&c);
    free(row);
    *len = n;
}

#endif
