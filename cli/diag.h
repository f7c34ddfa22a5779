/* Messages to the user on stderr, and the program's exit codes. */
#ifndef DOSESIM_DIAG_H
#define DOSESIM_DIAG_H

#if defined(__GNUC__)
#define DIAG_PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
#else
#define DIAG_PRINTF(fmt, args)
#endif

/* Exit codes (docs/dosesim.md, "Exit codes"). */
enum {
    EXIT_DONE = 0,        /* success */
    EXIT_IO = 1,          /* an output could not be written, or out of memory outside a run */
    EXIT_USAGE = 2,       /* usage or configuration error: nothing was run, nothing written */
    EXIT_SIMULATION = 3,  /* the simulation failed: what was computed is printed and written */
    EXIT_UNMET = 4        /* --require not met (run, compare), no feasible design (optimize) */
};

/* "dosesim: MESSAGE" on stderr. */
void diag_error(const char *fmt, ...) DIAG_PRINTF(1, 2);
/* MESSAGE on stderr as it is: for messages that begin with their own location ("pump.ini:12: "). */
void diag_located(const char *fmt, ...) DIAG_PRINTF(1, 2);

/* stdout: whether a write to it failed, with the system's reason kept from the first failure
 * (a full disk, a closed descriptor). diag_check_stdout after writing, diag_flush_stdout to push
 * out what is buffered; diag_finish_stdout at the end says what failed and turns a success
 * into EXIT_IO. */
void diag_check_stdout(void);
void diag_flush_stdout(void);
int diag_finish_stdout(int rc);

#endif
