/* SPDX-License-Identifier: BSD-3-Clause */
/* A handle's workspace: one block from the handle's allocator, kept between
 * calls and handed out in LIFO slices (internal.h). The library's buffers
 * are strictly nested (allocated, used, released in reverse order inside
 * one call), so a stack pointer is all the bookkeeping there is. */
#include <stdint.h>
#include <string.h>

#include "../internal.h"

size_t epi__ws_bytes(size_t count, size_t size)
{
    size_t b;
    if (size != 0 && count > SIZE_MAX / size)
        return SIZE_MAX;
    b = count * size;
    if (b > SIZE_MAX - (EPI__WS_ALIGN - 1))
        return SIZE_MAX;
    return (b + EPI__WS_ALIGN - 1) / EPI__WS_ALIGN * EPI__WS_ALIGN;
}

size_t epi__size_add(size_t a, size_t b)
{
    return a > SIZE_MAX - b ? SIZE_MAX : a + b;
}

static void *epi__ws_slice_alloc(void *ctx, size_t size)
{
    epi__workspace *ws = (epi__workspace *)ctx;
    size_t b = epi__ws_bytes(size, 1);
    if (ws->buf != NULL && b <= ws->cap - ws->used) {
        void *p = ws->buf + ws->used;
        ws->used += b;
        return p;
    }
    /* not reserved: the handle's allocator (a correct reserve never gets here) */
    return ws->parent->alloc(ws->parent->ctx, size);
}

static void epi__ws_slice_release(void *ctx, void *ptr)
{
    epi__workspace *ws = (epi__workspace *)ctx;
    uintptr_t p = (uintptr_t)ptr, b = (uintptr_t)ws->buf;
    if (ws->buf != NULL && p >= b && p < b + ws->cap) {
        ws->used = (size_t)(p - b); /* LIFO: this slice and any after it */
        return;
    }
    ws->parent->release(ws->parent->ctx, ptr);
}

void epi__ws_init(epi__workspace *ws, const epi__allocator *parent)
{
    memset(ws, 0, sizeof *ws);
    ws->parent = parent;
    ws->slices.alloc = epi__ws_slice_alloc;
    ws->slices.release = epi__ws_slice_release;
    ws->slices.ctx = ws;
}

epi_status epi__ws_reserve(epi__workspace *ws, size_t bytes)
{
    if (bytes <= ws->cap)
        return EPI_OK;
    /* release first: the peak is the new block, never old + new */
    epi__release(ws->parent, ws->buf);
    ws->buf = NULL;
    ws->cap = 0;
    ws->used = 0;
    if (bytes == SIZE_MAX)
        return EPI_E_NO_MEMORY;
    ws->buf = (unsigned char *)epi__alloc_array(ws->parent, bytes, 1);
    if (ws->buf == NULL)
        return EPI_E_NO_MEMORY;
    ws->cap = bytes;
    return EPI_OK;
}

const epi__allocator *epi__ws_allocator(const epi__workspace *ws)
{
    return &ws->slices;
}

void epi__ws_free(epi__workspace *ws)
{
    epi__release(ws->parent, ws->buf);
    ws->buf = NULL;
    ws->cap = 0;
    ws->used = 0;
}

epi_status epi__mask_grow(const epi__allocator *a, unsigned char **mask, size_t *cap, size_t n)
{
    if (*cap >= n)
        return EPI_OK;
    epi__release(a, *mask);
    *cap = 0;
    *mask = (unsigned char *)epi__alloc_array(a, n, 1);
    if (*mask == NULL)
        return EPI_E_NO_MEMORY;
    *cap = n;
    return EPI_OK;
}
