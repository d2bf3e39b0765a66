/* progress.h - a progress bar on stderr for long work, drawn only when stderr
 * is a terminal (ANIMIX_PROGRESS=always or =never overrides the check). */
#ifndef ANIMIX_PROGRESS_H
#define ANIMIX_PROGRESS_H

#include <stdbool.h>
#include <stdint.h>

typedef struct cli_progress {
    bool enabled;
    const char *label;
    uint64_t total;
    int shown_percent; /* last percentage drawn, -1 before the first */
} cli_progress;

/* Starts a bar for `total` steps of work named label (kept, not copied). */
void cli_progress_begin(cli_progress *p, const char *label, uint64_t total);
/* Redraws when the percentage changed. */
void cli_progress_update(cli_progress *p, uint64_t done);
/* Erases the bar. */
void cli_progress_end(cli_progress *p);
/* Erases the bar being drawn, if any, so a message can be printed; it is
 * drawn again at its next update. */
void cli_progress_interrupt(void);

#endif /* ANIMIX_PROGRESS_H */
