/* SPDX-License-Identifier: BSD-3-Clause */
/* The CLI's input readers on byte buffers (the API the fuzz targets call):
 * exact values, line numbers, all-or-nothing, buffers without terminator. */
#include <check.h>
#include <stdlib.h>
#include <string.h>

#include "corr_text.h"
#include "vgg.h"

/* Parse a string through an exactly-sized heap copy (no terminator). */
static int parse(const char *text, epi_corr_set *set, epi_corr_report *rep)
{
    size_t len = strlen(text);
    char *buf = (char *)malloc(len ? len : 1);
    int rc;
    memcpy(buf, text, len);
    rc = epi_corr_parse(len ? buf : NULL, len, set, rep);
    free(buf);
    return rc;
}

START_TEST(values_and_lines)
{
    epi_corr_set s;
    epi_corr_report r;
    ck_assert_int_eq(parse("\xEF\xBB\xBFx1,y1,x2,y2\r\n# c\n\n1 2 3 4\r\n-5.5e1,\t.25 , 7.,+8 # end\n9 10 11 12", &s, &r),
                     EPI_CORR_OK);
    ck_assert_uint_eq(s.n, 3);
    ck_assert_int_eq(r.has_header, 1);
    ck_assert_uint_eq(r.n_lines, 6);
    ck_assert(s.x1[0] == 1 && s.x1[1] == 2 && s.x2[0] == 3 && s.x2[1] == 4);
    ck_assert(s.x1[2] == -55 && s.x1[3] == 0.25 && s.x2[2] == 7 && s.x2[3] == 8);
    ck_assert(s.x1[4] == 9 && s.x2[5] == 12);
    ck_assert_uint_eq(s.line[0], 4);
    ck_assert_uint_eq(s.line[1], 5);
    ck_assert_uint_eq(s.line[2], 6);
    epi_corr_free(&s);
    ck_assert_ptr_null(s.x1);
    ck_assert_uint_eq(s.n, 0);
    epi_corr_free(NULL);
}
END_TEST

START_TEST(errors_all_or_nothing)
{
    epi_corr_set s;
    epi_corr_report r;
    /* a header is only the first content line; later text is an error */
    ck_assert_int_eq(parse("1 2 3 4\nx y z w\n1 2 3\n1 2 3 4 5\n1,,2,3\n1 2 3 4,\nnan 1 2 3\n1e400 1 2 3\n0x10 1 2 3\n"
                           "1 2 3 4\x01\n5 6 7 8\n",
                           &s, &r),
                     EPI_CORR_E_SYNTAX);
    ck_assert_uint_eq(s.n, 0);
    ck_assert_ptr_null(s.x1);
    ck_assert_ptr_null(s.x2);
    ck_assert_ptr_null(s.line);
    ck_assert_uint_eq(r.n_errors, 9);
    ck_assert_uint_eq(r.n_stored, 9);
    ck_assert_uint_eq(r.err[0].line, 2);
    ck_assert_ptr_nonnull(strstr(r.err[0].msg, "not a number"));
    ck_assert_uint_eq(r.err[1].line, 3);
    ck_assert_ptr_nonnull(strstr(r.err[1].msg, "found 3 fields"));
    ck_assert_ptr_nonnull(strstr(r.err[2].msg, "found 5 fields"));
    ck_assert_ptr_nonnull(strstr(r.err[3].msg, "field 2 is empty"));
    ck_assert_ptr_nonnull(strstr(r.err[4].msg, "field 5 is empty"));
    ck_assert_ptr_nonnull(strstr(r.err[5].msg, "\"nan\" is not a number"));
    ck_assert_ptr_nonnull(strstr(r.err[6].msg, "out of range"));
    ck_assert_ptr_nonnull(strstr(r.err[7].msg, "\"0x10\" is not a number"));
    ck_assert_uint_eq(r.err[8].line, 10);
    ck_assert_ptr_nonnull(strstr(r.err[8].msg, "control character"));
}
END_TEST

START_TEST(limits)
{
    epi_corr_set s;
    epi_corr_report r;
    char big[64 * 30 + 1];
    int i;
    ck_assert_int_eq(parse("", &s, &r), EPI_CORR_E_EMPTY);
    ck_assert_int_eq(parse("x1 y1 x2 y2\n# only comments\n", &s, &r), EPI_CORR_E_EMPTY);
    ck_assert_int_eq(epi_corr_parse(NULL, 5, &s, &r), EPI_CORR_E_INVALID);
    ck_assert_int_eq(epi_corr_parse("1 2 3 4", 7, NULL, &r), EPI_CORR_E_INVALID);
    ck_assert_int_eq(epi_corr_parse("1 2 3 4", 7, &s, NULL), EPI_CORR_E_INVALID);
    /* a NUL inside the buffer is a control character, not an end */
    ck_assert_int_eq(epi_corr_parse("1 2 3 4\n5 6\0 7 8\n", 16, &s, &r), EPI_CORR_E_SYNTAX);
    ck_assert_uint_eq(r.err[0].line, 2);
    /* the number ends at the buffer's end: no read past it */
    ck_assert_int_eq(parse("1 2 3 4", &s, &r), EPI_CORR_OK);
    ck_assert(s.x2[1] == 4);
    epi_corr_free(&s);
    /* 30 bad lines: 20 kept, all counted */
    big[0] = '\0';
    for (i = 0; i < 30; i++)
        strcat(big, "1 2 3\n");
    ck_assert_int_eq(parse(big, &s, &r), EPI_CORR_E_SYNTAX);
    ck_assert_uint_eq(r.n_errors, 30);
    ck_assert_uint_eq(r.n_stored, EPI_CORR_MAX_ERRORS);
    ck_assert_uint_eq(r.err[EPI_CORR_MAX_ERRORS - 1].line, EPI_CORR_MAX_ERRORS);
    ck_assert_str_eq(epi_corr_code_message(EPI_CORR_E_EMPTY),
                     "no correspondences (the input is empty, or only a header and comments)");
}
END_TEST

START_TEST(vgg_tables)
{
    epi_vgg_table tr, c1, c2;
    epi_vgg_pair p;
    char err[256];
    const char *tracks = "0 * 1\n1 2 -1\n* 0 0\n2 1 *\n", *k1 = "10 20\n30 40\n50 60\n", *k2 = "1 2\n3 4\n5.5 6.5";
    ck_assert_int_eq(epi_vgg_parse_table(tracks, strlen(tracks), "t", &tr, err, sizeof err), 0);
    ck_assert_uint_eq(tr.rows, 4);
    ck_assert_uint_eq(tr.cols, 3);
    ck_assert(tr.v[1] == -1 && tr.v[5] == -1);
    ck_assert_int_eq(epi_vgg_parse_table(k1, strlen(k1), "k1", &c1, err, sizeof err), 0);
    ck_assert_int_eq(epi_vgg_parse_table(k2, strlen(k2), "k2", &c2, err, sizeof err), 0);
    ck_assert_int_eq(epi_vgg_pair_from_tables(&tr, &c1, &c2, 0, 1, "t", &p, err, sizeof err), 0);
    ck_assert_uint_eq(p.n, 2);
    ck_assert(p.x1[0] == 30 && p.x1[1] == 40 && p.x2[0] == 5.5 && p.x2[1] == 6.5);
    ck_assert(p.x1[2] == 50 && p.x2[2] == 3);
    ck_assert_uint_eq(p.track[0], 1);
    ck_assert_uint_eq(p.track[1], 3);
    epi_vgg_free(&p);
    ck_assert_int_eq(epi_vgg_pair_from_tables(&tr, &c1, &c2, 1, 1, "t", &p, err, sizeof err), -1);
    ck_assert_int_eq(epi_vgg_pair_from_tables(&tr, &c1, &c2, 0, 3, "t", &p, err, sizeof err), -1);
    /* views 0 and 2: row 0 refers to corner 1 of a 3-row table: fine; make it 7 */
    tr.v[2] = 7;
    ck_assert_int_eq(epi_vgg_pair_from_tables(&tr, &c1, &c2, 0, 2, "t", &p, err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "t: track row 1 refers to a missing corner"));
    tr.v[2] = 0.5;
    ck_assert_int_eq(epi_vgg_pair_from_tables(&tr, &c1, &c2, 0, 2, "t", &p, err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "must be corner indices"));
    epi_vgg_table_free(&tr);
    epi_vgg_table_free(&c1);
    epi_vgg_table_free(&c2);
    ck_assert_int_eq(epi_vgg_parse_table("1 2\n3\n", 6, "bad", &tr, err, sizeof err), -1);
    ck_assert_str_eq(err, "bad:2: 1 columns, expected 2 as on the first line");
    ck_assert_int_eq(epi_vgg_parse_table("1 2\n3 inf\n", 10, "bad", &tr, err, sizeof err), -1);
    ck_assert_str_eq(err, "bad:2: column 2 is not a number");
    ck_assert_int_eq(epi_vgg_parse_table("1 2\n3 4e\n", 9, "bad", &tr, err, sizeof err), -1);
    ck_assert_ptr_null(tr.v);
    ck_assert_int_eq(epi_vgg_parse_table("1 2\n3 4", 7, "ok", &tr, err, sizeof err), 0);
    ck_assert(tr.rows == 2 && tr.v[3] == 4);
    epi_vgg_table_free(&tr);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("readers");
    TCase *tc = tcase_create("core");
    SRunner *sr;
    int failed;
    tcase_add_test(tc, values_and_lines);
    tcase_add_test(tc, errors_all_or_nothing);
    tcase_add_test(tc, limits);
    tcase_add_test(tc, vgg_tables);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
