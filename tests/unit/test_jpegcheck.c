/* jpegcheck: whole JPEGs (libjpeg's own, baseline and progressive) pass,
 * and every cut of them, a frame that says more rows than the data has,
 * one that names a quantisation table not there and a scan with no frame
 * are refused. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <string.h>

#include "formats/jpegcheck.h"
#include "jpegmake.h"

/* The offset of the first marker m after the start of image. */
static size_t find_marker(const unsigned char *b, size_t n, unsigned char m)
{
    for (size_t i = 2; i + 1 < n; i++)
        if (b[i] == 0xFF && b[i + 1] == m)
            return i;
    fail_msg("no marker %02X", m);
    return 0;
}

/* Every length short of the whole is refused, the end cut ones as cut. */
static void every_cut(int progressive)
{
    char why[JPEGCHECK_WHY_MAX];
    unsigned char *j;
    size_t n;

    jpegmake(24, 17, progressive, &j, &n);
    assert_true(n > 300);
    assert_int_equal(jpegcheck(j, n, why), 0);
    assert_string_equal(why, "");
    for (size_t k = 0; k < n; k++) {
        assert_int_equal(jpegcheck(j, k, why), -EINVAL);
        assert_true(strlen(why) > 10);
    }
    /* Cut inside the last scan's data or its EOI: libjpeg's only sign is a warning. */
    assert_int_equal(jpegcheck(j, n - 1, why), -EINVAL);
    assert_string_equal(why, "ends before its EOI marker (cut short?)");
    assert_int_equal(jpegcheck(j, n - 40, why), -EINVAL);
    assert_string_equal(why, "ends before its EOI marker (cut short?)");
    free(j);
}

static void test_baseline_cuts(void **state)
{
    (void)state;
    every_cut(0);
}

static void test_progressive_cuts(void **state)
{
    (void)state;
    every_cut(1);
}

static void test_inconsistent(void **state)
{
    char why[JPEGCHECK_WHY_MAX];
    unsigned char *j;
    size_t n, sof;

    (void)state;
    jpegmake(16, 16, 0, &j, &n);
    sof = find_marker(j, n, 0xC0);
    /* The frame says 64 rows; the scan's data has 16. */
    j[sof + 5] = 0;
    j[sof + 6] = 64;
    assert_int_equal(jpegcheck(j, n, why), -EINVAL);
    j[sof + 6] = 16;
    assert_int_equal(jpegcheck(j, n, why), 0);
    /* The first component's quantisation table is 3, which no DQT defines. */
    j[sof + 12] = 3;
    assert_int_equal(jpegcheck(j, n, why), -EINVAL);
    assert_non_null(strstr(why, "does not decode"));
    free(j);
    /* A start of scan with no frame before it. */
    jpegmake(16, 16, 0, &j, &n);
    j[sof + 1] = 0xEF;
    assert_int_equal(jpegcheck(j, n, why), -EINVAL);
    /* Not a JPEG at all, and nothing. */
    assert_int_equal(jpegcheck((const uint8_t *)"GIF89a", 6, why), -EINVAL);
    assert_int_equal(jpegcheck(j, 0, why), -EINVAL);
    free(j);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_baseline_cuts),
        cmocka_unit_test(test_progressive_cuts),
        cmocka_unit_test(test_inconsistent),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
