/* SPDX-License-Identifier: BSD-3-Clause */
/* "Did you mean": the closest of a list of words to a mistyped one, by
 * edit distance (insertions, deletions, substitutions and transpositions of
 * neighbours, each costing 1; '-' and '_' are the same letter). */
#include <string.h>

#include "cli.h"

#define EPI_CLI_WORD_MAX 64

static int epi_cli_same_letter(char a, char b)
{
    if (a == '_')
        a = '-';
    if (b == '_')
        b = '-';
    return a == b;
}

/* optimal string alignment distance of a and b (both shorter than EPI_CLI_WORD_MAX) */
static size_t epi_cli_distance(const char *a, const char *b)
{
    size_t d[EPI_CLI_WORD_MAX + 1][EPI_CLI_WORD_MAX + 1];
    size_t la = strlen(a), lb = strlen(b), i, j;
    for (i = 0; i <= la; i++)
        d[i][0] = i;
    for (j = 0; j <= lb; j++)
        d[0][j] = j;
    for (i = 1; i <= la; i++)
        for (j = 1; j <= lb; j++) {
            size_t cost = epi_cli_same_letter(a[i - 1], b[j - 1]) ? 0 : 1, v = d[i - 1][j - 1] + cost;
            if (d[i - 1][j] + 1 < v)
                v = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < v)
                v = d[i][j - 1] + 1;
            if (i > 1 && j > 1 && epi_cli_same_letter(a[i - 1], b[j - 2]) &&
                epi_cli_same_letter(a[i - 2], b[j - 1]) && d[i - 2][j - 2] + 1 < v)
                v = d[i - 2][j - 2] + 1;
            d[i][j] = v;
        }
    return d[la][lb];
}

const char *epi_cli_closest(const char *word, const char *const *candidates, size_t n)
{
    const char *best = NULL;
    size_t i, best_d = (size_t)-1, len = strlen(word), limit;
    if (len >= EPI_CLI_WORD_MAX)
        return NULL;
    /* a third of the word, at least 1 and at most 3 edits: "metod" -> "method",
     * but no suggestion for words that share little with any candidate */
    limit = len / 3 < 1 ? 1 : len / 3 > 3 ? 3 : len / 3;
    for (i = 0; i < n; i++) {
        size_t d;
        if (candidates[i] == NULL || strlen(candidates[i]) >= EPI_CLI_WORD_MAX)
            continue;
        d = epi_cli_distance(word, candidates[i]);
        if (d < best_d) {
            best_d = d;
            best = candidates[i];
        }
    }
    return best_d <= limit ? best : NULL;
}
