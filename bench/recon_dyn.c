/* SPDX-License-Identifier: BSD-3-Clause */
#define _GNU_SOURCE /* RTLD_DEFAULT */
#include "recon_dyn.h"

#include <dlfcn.h>
#include <string.h>

/* ISO C has no conversion from object to function pointers; POSIX
 * guarantees that dlsym's result can be used this way. */
static int epi_bench_sym(const char *name, void *fn_ptr_out)
{
    void *p = dlsym(RTLD_DEFAULT, name);
    if (p == NULL)
        return -1;
    memcpy(fn_ptr_out, &p, sizeof p);
    return 0;
}

int epi_bench_recon_api_load(epi_bench_recon_api *api)
{
    memset(api, 0, sizeof *api);
    if (epi_bench_sym("epi_recon_create", &api->create) != 0 || epi_bench_sym("epi_recon_free", &api->release) != 0 ||
        epi_bench_sym("epi_recon_set_param", &api->set_param) != 0 ||
        epi_bench_sym("epi_recon_set_principal_points", &api->set_principal_points) != 0 ||
        epi_bench_sym("epi_recon_run", &api->run) != 0 ||
        epi_bench_sym("epi_recon_fundamental", &api->fundamental) != 0) {
        memset(api, 0, sizeof *api);
        return -1;
    }
    return 0;
}
