/* The stderr progress bar. */
#include "progress.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define BAR_WIDTH 32

/* The bar on screen (one at a time: the tool is single-threaded when drawing). */
static cli_progress *shown_bar;

static bool progress_wanted(void)
{
    const char *force = getenv("ANIMIX_PROGRESS");
    if (force && strcmp(force, "always") == 0)
        return true;
    if (force && strcmp(force, "never") == 0)
        return false;
    return isatty(STDERR_FILENO) == 1;
}

void cli_progress_begin(cli_progress *p, const char *label, uint64_t total)
{
    p->enabled = progress_wanted() && total > 0;
    p->label = label;
    p->total = total;
    p->shown_percent = -1;
    cli_progress_update(p, 0);
}

void cli_progress_update(cli_progress *p, uint64_t done)
{
    if (!p->enabled)
        return;
    if (done > p->total)
        done = p->total;
    int percent = (int)(done * 100 / p->total);
    if (percent == p->shown_percent)
        return;
    p->shown_percent = percent;
    char bar[BAR_WIDTH + 1];
    int filled = percent * BAR_WIDTH / 100;
    for (int i = 0; i < BAR_WIDTH; i++)
        bar[i] = i < filled ? '#' : '.';
    bar[BAR_WIDTH] = '\0';
    fprintf(stderr, "\ranimix: %s [%s] %3d%%", p->label, bar, percent);
    fflush(stderr);
    shown_bar = p;
}

static void erase_line(const cli_progress *p)
{
    int width = (int)strlen("animix: ") + (int)strlen(p->label) + BAR_WIDTH + 8;
    fprintf(stderr, "\r%*s\r", width, "");
    fflush(stderr);
}

void cli_progress_interrupt(void)
{
    if (!shown_bar)
        return;
    erase_line(shown_bar);
    shown_bar->shown_percent = -1;
    shown_bar = NULL;
}

void cli_progress_end(cli_progress *p)
{
    if (!p->enabled)
        return;
    if (shown_bar == p) {
        erase_line(p);
        shown_bar = NULL;
    }
    p->enabled = false;
}
