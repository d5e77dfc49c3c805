/* SPDX-License-Identifier: BSD-3-Clause */
#define _GNU_SOURCE
#include "mem_count.h"

#include <malloc.h>
#include <stdlib.h>
#include <string.h>

/* glibc's own entry points (exported by libc.so.6) */
extern void *__libc_malloc(size_t size);
extern void *__libc_calloc(size_t nmemb, size_t size);
extern void *__libc_realloc(void *ptr, size_t size);
extern void __libc_free(void *ptr);

static int epi_mem_on;
static size_t epi_mem_allocs, epi_mem_bytes;
static long long epi_mem_live, epi_mem_peak;

static void epi_mem_add(void *p)
{
    if (p != NULL && epi_mem_on) {
        size_t sz = malloc_usable_size(p);
        epi_mem_allocs++;
        epi_mem_bytes += sz;
        epi_mem_live += (long long)sz;
        if (epi_mem_live > epi_mem_peak)
            epi_mem_peak = epi_mem_live;
    }
}

static void epi_mem_sub(void *p)
{
    if (p != NULL && epi_mem_on)
        epi_mem_live -= (long long)malloc_usable_size(p);
}

void *malloc(size_t size)
{
    void *p = __libc_malloc(size);
    epi_mem_add(p);
    return p;
}

void *calloc(size_t nmemb, size_t size)
{
    void *p = __libc_calloc(nmemb, size);
    epi_mem_add(p);
    return p;
}

void *realloc(void *ptr, size_t size)
{
    void *p;
    epi_mem_sub(ptr);
    p = __libc_realloc(ptr, size);
    if (p != NULL)
        epi_mem_add(p);
    else if (ptr != NULL && size != 0 && epi_mem_on) /* failed: the old block lives on */
        epi_mem_live += (long long)malloc_usable_size(ptr);
    return p;
}

void free(void *ptr)
{
    epi_mem_sub(ptr);
    __libc_free(ptr);
}

void epi_mem_begin(void)
{
    epi_mem_allocs = epi_mem_bytes = 0;
    epi_mem_live = epi_mem_peak = 0;
    epi_mem_on = 1;
}

void epi_mem_end(epi_mem_stats *out)
{
    epi_mem_on = 0;
    out->allocations = epi_mem_allocs;
    out->bytes = epi_mem_bytes;
    out->peak = epi_mem_peak > 0 ? (size_t)epi_mem_peak : 0;
}
