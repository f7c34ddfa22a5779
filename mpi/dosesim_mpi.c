/* dosesim-mpi sweep: `dosesim sweep` across the ranks of an MPI job (docs/dosesim.md, "On a
 * cluster"). Every rank builds the same study from the same options; rank 0 opens the journal
 * (or resumes it), deals the designs still to compute in chunks to ranks 1..N-1 as they ask for
 * work, journals the rows they send back and writes the file, exactly as the threaded command
 * does. Chunks shrink as the work runs out (a tenth of what is left per rank, at most 64
 * designs), so one slow design near the end does not keep the other ranks idle. With one rank,
 * rank 0 computes the study itself. */
#include <mpi.h>

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "args.h"
#include "diag.h"
#include "help.h"
#include "study.h"
#include "study_pool.h"
#include "study_rows.h"
#include "study_run.h"
#include "study_session.h"

enum { TAG_ROWS = 1, TAG_WORK = 2 };
enum { MAX_CHUNK = 64 };

/* A worker's message to rank 0: records of [uint64 index][uint32 failed][uint32 length][row],
 * possibly none (the first request for work). */
typedef struct buffer {
    char *data;
    size_t used, capacity;
} buffer_t;

static int buffer_put(buffer_t *b, const void *data, size_t n)
{
    if (b->used + n > b->capacity) {
        size_t capacity = b->capacity ? 2 * b->capacity : 65536;
        while (capacity < b->used + n) capacity *= 2;
        char *grown = realloc(b->data, capacity);
        if (grown == NULL) return -1;
        b->data = grown, b->capacity = capacity;
    }
    memcpy(b->data + b->used, data, n);
    b->used += n;
    return 0;
}

static int add_record(buffer_t *b, const study_t *s, const study_result_t *r)
{
    char *text = study_row_text(s, r);
    if (text == NULL) return -1;
    uint64_t index = r->index;
    uint32_t failed = r->status != RESULT_OK, length = (uint32_t)strlen(text);
    int rc = buffer_put(b, &index, sizeof index) | buffer_put(b, &failed, sizeof failed) |
             buffer_put(b, &length, sizeof length) | buffer_put(b, text, length);
    free(text);
    return rc;
}

static void store_records(sweep_session_t *ss, const char *data, size_t n)
{
    size_t at = 0;
    while (at + 16 <= n) {
        uint64_t index;
        uint32_t failed, length;
        memcpy(&index, data + at, 8), memcpy(&failed, data + at + 8, 4), memcpy(&length, data + at + 12, 4);
        at += 16;
        if (at + length > n) break;
        char *text = malloc((size_t)length + 1);
        if (text != NULL) memcpy(text, data + at, length), text[length] = '\0';
        session_store_text(ss, (size_t)index, text, (int)failed);
        at += length;
    }
}

static void worker(const study_t *s)
{
    buffer_t out = {NULL, 0, 0};
    void *mem = malloc(dose_model_size());
    study_result_t *r = malloc(sizeof *r);
    uint64_t chunk[MAX_CHUNK];
    if (mem == NULL || r == NULL) {
        diag_error("out of memory on a worker rank");
        MPI_Abort(MPI_COMM_WORLD, EXIT_IO);
    }
    for (;;) {
        MPI_Send(out.data, (int)out.used, MPI_BYTE, 0, TAG_ROWS, MPI_COMM_WORLD);
        out.used = 0;
        MPI_Status st;
        int count;
        MPI_Recv(chunk, MAX_CHUNK, MPI_UINT64_T, 0, TAG_WORK, MPI_COMM_WORLD, &st);
        MPI_Get_count(&st, MPI_UINT64_T, &count);
        if (count == 0) break;
        for (int k = 0; k < count; k++) {
            study_run_design(s, study_design_index(s, (size_t)chunk[k]), mem, r);
            if (add_record(&out, s, r) != 0) {
                diag_error("out of memory on a worker rank");
                MPI_Abort(MPI_COMM_WORLD, EXIT_IO);
            }
        }
    }
    free(out.data);
    free(mem);
    free(r);
}

/* Rank 0 waits with MPI_Iprobe and short sleeps rather than a blocking receive, which in Open MPI
 * spins and would take a core from the workers when the job is oversubscribed. */
static void deal(sweep_session_t *ss, int nworkers)
{
    size_t next = 0;
    int active = nworkers;
    buffer_t in = {NULL, 0, 0};
    while (active > 0) {
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, TAG_ROWS, MPI_COMM_WORLD, &flag, &st);
        if (!flag) {
            progress_update(&ss->progress, ss->done, ss->failed, 0);
            struct timespec pause = {0, 1000000L};
            nanosleep(&pause, NULL);
            continue;
        }
        int bytes;
        MPI_Get_count(&st, MPI_BYTE, &bytes);
        if ((size_t)bytes > in.capacity) {
            char *grown = realloc(in.data, (size_t)bytes);
            if (grown == NULL) {
                diag_error("out of memory receiving rows");
                MPI_Abort(MPI_COMM_WORLD, EXIT_IO);
            }
            in.data = grown, in.capacity = (size_t)bytes;
        }
        MPI_Recv(in.data, bytes, MPI_BYTE, st.MPI_SOURCE, TAG_ROWS, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        store_records(ss, in.data, (size_t)bytes);
        size_t left = ss->nmissing - next;
        size_t n = left / (10 * (size_t)nworkers);
        n = n < 1 ? 1 : n > MAX_CHUNK ? MAX_CHUNK : n;
        if (n > left) n = left;
        uint64_t chunk[MAX_CHUNK];
        for (size_t k = 0; k < n; k++) chunk[k] = ss->missing[next++];
        MPI_Send(chunk, (int)n, MPI_UINT64_T, st.MPI_SOURCE, TAG_WORK, MPI_COMM_WORLD);
        if (n == 0) active--;
    }
    free(in.data);
}

/* Every rank must have built the very same study (the same files on every node). */
static int same_study_everywhere(const study_t *s, int rank)
{
    char root[17];
    memcpy(root, s->fingerprint, sizeof root);
    MPI_Bcast(root, sizeof root, MPI_CHAR, 0, MPI_COMM_WORLD);
    int mine = memcmp(root, s->fingerprint, sizeof root) == 0, all = 0;
    if (!mine)
        diag_error("rank %d: the study differs from rank 0's (study %s, not %s): are the config and --designs "
                   "files the same on every node?", rank, s->fingerprint, root);
    MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    return all;
}

static int run_sweep(const options_t *o, int rank, int size)
{
    study_t study;
    int rc = rank == 0 ? study_build(&study, o) : EXIT_DONE;
    MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD); /* rank 0 says what is wrong, once */
    if (rc != EXIT_DONE) {
        if (rank == 0) study_free(&study);
        return rc;
    }
    if (rank != 0 && study_build(&study, o) != EXIT_DONE) rc = EXIT_USAGE;
    int ok = rc == EXIT_DONE, all = 0;
    MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (!all || !same_study_everywhere(&study, rank)) {
        study_free(&study);
        return EXIT_USAGE;
    }
    sweep_session_t ss;
    if (rank == 0) rc = session_open(&ss, &study, o->resume, o->quiet);
    MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
    int complete = rank == 0 && rc == EXIT_DONE && ss.complete;
    MPI_Bcast(&complete, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (rc == EXIT_DONE && complete) {
        if (rank == 0 && !o->quiet)
            diag_error("sweep: '%s' holds this study complete already; nothing to do", study.out_path);
    } else if (rc == EXIT_DONE) {
        if (size == 1)
            rc = study_pool_run(&ss, 1);
        else if (rank == 0)
            deal(&ss, size - 1);
        else
            worker(&study);
        if (rank == 0 && rc == EXIT_DONE) rc = session_finish(&ss);
        if (rank == 0 && rc == EXIT_DONE && !o->quiet && ss.failed > 0)
            diag_error("sweep: %zu of %zu designs did not run to the end (see the status column of '%s')", ss.failed,
                       study.npositions, study.out_path);
    }
    if (rank == 0) session_free(&ss);
    study_free(&study);
    return rc;
}

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    int rank, size;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    options_t o;
    /* A usage error is the same on every rank: only rank 0 says it. */
    int saved_stderr = -1;
    if (rank != 0 && (saved_stderr = dup(STDERR_FILENO)) >= 0 && freopen("/dev/null", "w", stderr) == NULL) {
        saved_stderr = -1;
    }
    int rc = args_parse(argc, argv, &o);
    if (saved_stderr >= 0) {
        fflush(stderr);
        dup2(saved_stderr, STDERR_FILENO);
        close(saved_stderr);
    }
    if (rc == EXIT_DONE && o.command == COMMAND_HELP) {
        if (rank == 0) help_print(stdout, COMMAND_SWEEP);
    } else if (rc == EXIT_DONE && o.command != COMMAND_SWEEP) {
        if (rank == 0) diag_error("dosesim-mpi runs 'sweep' only (dosesim-mpi sweep OPTIONS; see 'dosesim sweep --help')");
        rc = EXIT_USAGE;
    } else if (rc == EXIT_DONE) {
        rc = run_sweep(&o, rank, size);
    }
    args_free(&o);
    MPI_Finalize();
    return rc;
}
