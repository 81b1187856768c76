#include "formats/jpegcheck.h"

#include <errno.h>
#include <setjmp.h>
#include <stdio.h>
#include <string.h>

#include <jpeglib.h>
#include <jerror.h>

/* libjpeg's error manager with where to jump back to and what was said. */
struct check_err {
    struct jpeg_error_mgr mgr;
    jmp_buf back;
    char *why;
};

/* An error or a warning ends the decode: libjpeg must never exit, and its
 * warnings are what a cut or corrupt file gives. */
static void check_fail(j_common_ptr cinfo)
{
    struct check_err *e = (struct check_err *)cinfo->err;
    char msg[JMSG_LENGTH_MAX];

    if (e->mgr.msg_code == JWRN_JPEG_EOF) {
        snprintf(e->why, JPEGCHECK_WHY_MAX, "ends before its EOI marker (cut short?)");
    } else {
        e->mgr.format_message(cinfo, msg);
        snprintf(e->why, JPEGCHECK_WHY_MAX, "does not decode: %.150s", msg);
    }
    longjmp(e->back, 1);
}

/* Trace messages (level 1 and up) are not faults; a warning (-1) is. */
static void check_message(j_common_ptr cinfo, int level)
{
    if (level < 0)
        check_fail(cinfo);
}

int jpegcheck(const uint8_t *b, size_t n, char why[JPEGCHECK_WHY_MAX])
{
    struct jpeg_decompress_struct cinfo;
    struct check_err err;
    JSAMPARRAY row;

    why[0] = '\0';
    cinfo.err = jpeg_std_error(&err.mgr);
    err.mgr.error_exit = check_fail;
    err.mgr.emit_message = check_message;
    err.why = why;
    if (setjmp(err.back)) {
        jpeg_destroy_decompress(&cinfo);
        /* libjpeg's allocations failing are its only non-format error. */
        return err.mgr.msg_code == JERR_OUT_OF_MEMORY ? -ENOMEM : -EINVAL;
    }
    jpeg_create_decompress(&cinfo);
    /* jpeg_mem_src does not write to the bytes; its prototype is older than const. */
    jpeg_mem_src(&cinfo, (unsigned char *)b, (unsigned long)n);
    jpeg_read_header(&cinfo, TRUE);
    cinfo.dct_method = JDCT_ISLOW;
    jpeg_start_decompress(&cinfo);
    /* One row, freed with cinfo (also when an error jumps back). */
    row = cinfo.mem->alloc_sarray((j_common_ptr)&cinfo, JPOOL_IMAGE,
                                  cinfo.output_width * (JDIMENSION)cinfo.output_components, 1);
    while (cinfo.output_scanline < cinfo.output_height)
        jpeg_read_scanlines(&cinfo, row, 1);
    /* Reads on to EOI: markers after the last scan must be whole too. */
    jpeg_finish_decompress(&cinfo);
    jpeg_destroy_decompress(&cinfo);
    return 0;
}
