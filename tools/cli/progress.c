/* SPDX-License-Identifier: BSD-3-Clause */
/* The progress line: on a terminal, an input that takes more than a second
 * shows "epipolar: <stage> (N.N s)" on stderr, redrawn every quarter
 * second by an interval timer and erased before the results are printed.
 * Quiet when stderr is not a terminal or with --quiet. The signal handler
 * only formats into a local buffer and calls write(2) (async-signal-safe). */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <string.h>
#include <sys/time.h>
#include <unistd.h>

#include "cli.h"

#define EPI_CLI_TICK_MS 250
#define EPI_CLI_DELAY_MS 1000

static char epi_cli_stage[2][160];
static volatile sig_atomic_t epi_cli_stage_ix, epi_cli_ticks, epi_cli_drawn, epi_cli_active;

static void epi_cli_progress_tick(int sig)
{
    char line[256];
    size_t k = 0, m;
    long ms;
    const char *s = epi_cli_stage[epi_cli_stage_ix];
    (void)sig;
    epi_cli_ticks++;
    ms = (long)epi_cli_ticks * EPI_CLI_TICK_MS + EPI_CLI_DELAY_MS - EPI_CLI_TICK_MS;
    memcpy(line, "\r\033[Kepipolar: ", 14);
    k = 14;
    m = strlen(s);
    memcpy(line + k, s, m);
    k += m;
    {
        char digits[24];
        int nd = 0;
        long whole = ms / 1000;
        line[k++] = ' ';
        line[k++] = '(';
        do {
            digits[nd++] = (char)('0' + whole % 10);
            whole /= 10;
        } while (whole > 0);
        while (nd > 0)
            line[k++] = digits[--nd];
        line[k++] = '.';
        line[k++] = (char)('0' + (ms / 100) % 10);
        memcpy(line + k, " s)", 3);
        k += 3;
    }
    if (write(STDERR_FILENO, line, k) > 0)
        epi_cli_drawn = 1;
}

static void epi_cli_copy_stage(const char *what)
{
    int next = 1 - epi_cli_stage_ix;
    size_t m = strlen(what);
    if (m >= sizeof epi_cli_stage[0])
        m = sizeof epi_cli_stage[0] - 1;
    memcpy(epi_cli_stage[next], what, m);
    epi_cli_stage[next][m] = '\0';
    epi_cli_stage_ix = next;
}

void epi_cli_progress_start(int quiet, const char *what)
{
    struct sigaction sa;
    struct itimerval it;
    if (quiet || !isatty(STDERR_FILENO) || epi_cli_active)
        return;
    epi_cli_copy_stage(what);
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = epi_cli_progress_tick;
    sa.sa_flags = SA_RESTART;
    sigemptyset(&sa.sa_mask);
    if (sigaction(SIGALRM, &sa, NULL) != 0)
        return;
    memset(&it, 0, sizeof it);
    it.it_value.tv_sec = EPI_CLI_DELAY_MS / 1000;
    it.it_value.tv_usec = (EPI_CLI_DELAY_MS % 1000) * 1000;
    it.it_interval.tv_usec = EPI_CLI_TICK_MS * 1000;
    epi_cli_ticks = 0;
    epi_cli_drawn = 0;
    if (setitimer(ITIMER_REAL, &it, NULL) == 0)
        epi_cli_active = 1;
}

void epi_cli_progress_stage(const char *what)
{
    if (epi_cli_active)
        epi_cli_copy_stage(what);
}

void epi_cli_progress_stop(void)
{
    struct itimerval it;
    if (!epi_cli_active)
        return;
    memset(&it, 0, sizeof it);
    (void)setitimer(ITIMER_REAL, &it, NULL);
    signal(SIGALRM, SIG_IGN);
    epi_cli_active = 0;
    if (epi_cli_drawn) {
        /* erase the line so that results and errors start in column 0 */
        if (write(STDERR_FILENO, "\r\033[K", 4) < 0)
            epi_cli_drawn = 0;
        epi_cli_drawn = 0;
    }
}
