/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Replay driver for builds without libFuzzer (gcc, or any compiler): feeds
 * every file named on the command line, or every regular file inside a
 * directory named there, to LLVMFuzzerTestOneInput once, in sorted order.
 * A violated property aborts, so ctest reports the input that broke it
 * (the driver prints each name before running it).
 */
#define _POSIX_C_SOURCE 200809L /* opendir, stat */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int run_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    uint8_t *buf;
    long len;
    size_t got;
    if (f == NULL) {
        fprintf(stderr, "cannot open %s\n", path);
        return -1;
    }
    if (fseek(f, 0, SEEK_END) != 0 || (len = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        fprintf(stderr, "cannot size %s\n", path);
        return -1;
    }
    /* libFuzzer hands over a buffer of exactly the input's size; so do we,
     * so that ASan sees reads one past the end */
    buf = (uint8_t *)malloc(len > 0 ? (size_t)len : 1);
    if (buf == NULL) {
        fclose(f);
        return -1;
    }
    got = fread(buf, 1, (size_t)len, f);
    fclose(f);
    if (got != (size_t)len) {
        free(buf);
        fprintf(stderr, "cannot read %s\n", path);
        return -1;
    }
    fprintf(stderr, "running %s (%ld bytes)\n", path, len);
    LLVMFuzzerTestOneInput(buf, got);
    free(buf);
    return 0;
}

static int cmp_names(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static int run_path(const char *path, long *count)
{
    struct stat st;
    DIR *d;
    struct dirent *ent;
    char **names = NULL;
    size_t nn = 0, cap = 0, k;
    int status = 0;
    if (stat(path, &st) != 0) {
        fprintf(stderr, "no such file or directory: %s\n", path);
        return -1;
    }
    if (!S_ISDIR(st.st_mode)) {
        (*count)++;
        return run_file(path);
    }
    d = opendir(path);
    if (d == NULL)
        return -1;
    while ((ent = readdir(d)) != NULL) {
        size_t len;
        char *full;
        if (ent->d_name[0] == '.')
            continue;
        len = strlen(path) + strlen(ent->d_name) + 2;
        full = (char *)malloc(len);
        if (full == NULL)
            break;
        snprintf(full, len, "%s/%s", path, ent->d_name);
        if (stat(full, &st) != 0 || !S_ISREG(st.st_mode)) {
            free(full);
            continue;
        }
        if (nn == cap) {
            char **grown;
            cap = cap ? 2 * cap : 64;
            grown = (char **)realloc(names, cap * sizeof *names);
            if (grown == NULL) {
                free(full);
                break;
            }
            names = grown;
        }
        names[nn++] = full;
    }
    closedir(d);
    if (nn > 0)
        qsort(names, nn, sizeof *names, cmp_names);
    for (k = 0; k < nn; k++) {
        if (run_file(names[k]) != 0)
            status = -1;
        (*count)++;
        free(names[k]);
    }
    free(names);
    return status;
}

int main(int argc, char **argv)
{
    long count = 0;
    int i, status = 0;
    if (argc < 2) {
        fprintf(stderr, "usage: %s FILE_OR_DIR...\n", argv[0]);
        return 2;
    }
    for (i = 1; i < argc; i++)
        if (run_path(argv[i], &count) != 0)
            status = 1;
    fprintf(stderr, "%ld inputs replayed\n", count);
    if (count == 0) /* an empty corpus proves nothing */
        return 1;
    return status;
}
