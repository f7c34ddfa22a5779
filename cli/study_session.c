/* The session. A row is stored under the lock: journaled first (one write), then kept, so that
 * the journal never lacks a row the final file has. */
#include "study_session.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "diag.h"
#include "outfile.h"
#include "study_meta.h"
#include "study_rows.h"

static int access_journal_missing(const study_t *s)
{
    size_t n = strlen(s->out_path) + sizeof ".journal";
    char *path = malloc(n);
    if (path == NULL) return 0;
    snprintf(path, n, "%s.journal", s->out_path);
    int missing = access(path, F_OK) != 0 && errno == ENOENT;
    free(path);
    return missing;
}

static size_t position_of(const study_t *s, size_t index) { return (index - s->shard_k) / s->shard_m; }

static int take_journal_row(size_t index, char *text, void *user)
{
    sweep_session_t *ss = user;
    size_t p = position_of(ss->study, index);
    if (ss->rows[p] != NULL) { /* the same design twice: a row is the same wherever it is made */
        free(text);
        return 0;
    }
    ss->rows[p] = text;
    ss->done++;
    return 0;
}

int session_open(sweep_session_t *ss, const study_t *s, int resume, int quiet)
{
    memset(ss, 0, sizeof *ss);
    ss->study = s;
    ss->journal.fd = -1;
    pthread_mutex_init(&ss->lock, NULL);
    pthread_cond_init(&ss->changed, NULL);
    ss->rows = calloc(s->npositions, sizeof *ss->rows);
    ss->missing = malloc(s->npositions * sizeof *ss->missing);
    if (ss->rows == NULL || ss->missing == NULL) {
        diag_error("out of memory for %zu designs", s->npositions);
        return EXIT_IO;
    }
    if (resume && study_output_complete(s) && access_journal_missing(s)) {
        ss->complete = 1; /* the sweep had ended: nothing to compute, nothing to write */
        return EXIT_DONE;
    }
    int rc = journal_open(&ss->journal, s, resume, take_journal_row, ss);
    if (rc != EXIT_DONE) return rc;
    for (size_t p = 0; p < s->npositions; p++)
        if (ss->rows[p] == NULL) ss->missing[ss->nmissing++] = p;
    progress_begin(&ss->progress, !quiet, s->npositions, ss->done);
    return EXIT_DONE;
}

void session_store_text(sweep_session_t *ss, size_t index, char *text, int failed)
{
    pthread_mutex_lock(&ss->lock);
    if (text == NULL) {
        ss->out_of_memory = 1;
    } else {
        size_t p = position_of(ss->study, index);
        if (ss->rows[p] == NULL) {
            journal_append(&ss->journal, index, text);
            ss->rows[p] = text;
            ss->done++;
            ss->failed += failed != 0;
        } else {
            free(text);
        }
    }
    pthread_mutex_unlock(&ss->lock);
}

void session_store(sweep_session_t *ss, const study_result_t *r)
{
    session_store_text(ss, r->index, study_row_text(ss->study, r), r->status != RESULT_OK);
}

static int write_rows(sweep_session_t *ss, outfile_t *out)
{
    const study_t *s = ss->study;
    study_write_header(out->f, s);
    for (size_t p = 0; p < s->npositions; p++) {
        fputs(ss->rows[p], out->f);
        fputc('\n', out->f);
    }
    return outfile_commit(out);
}

int session_finish(sweep_session_t *ss)
{
    const study_t *s = ss->study;
    if (ss->complete) return EXIT_DONE;
    progress_update(&ss->progress, ss->done, ss->failed, 1);
    progress_end(&ss->progress);
    if (ss->out_of_memory || ss->done != s->npositions) {
        diag_error("out of memory keeping the rows; the journal '%s' keeps those done: run again with --resume",
                   ss->journal.path);
        return EXIT_IO;
    }
    char *meta_path = study_meta_path(s->out_path);
    outfile_t out, meta;
    if (meta_path == NULL || outfile_open(&out, s->out_path) != 0) {
        free(meta_path);
        return EXIT_IO;
    }
    if (outfile_open(&meta, meta_path) != 0) {
        outfile_abort(&out);
        free(meta_path);
        return EXIT_IO;
    }
    study_meta_write(meta.f, s, s->shard_k + 1, s->shard_m, s->npositions);
    int failed = write_rows(ss, &out) != 0;
    if (failed)
        outfile_abort(&meta);
    else
        failed = outfile_commit(&meta) != 0;
    free(meta_path);
    if (failed) return EXIT_IO;
    journal_close(&ss->journal, 1);
    return EXIT_DONE;
}

void session_free(sweep_session_t *ss)
{
    journal_close(&ss->journal, 0);
    if (ss->rows != NULL)
        for (size_t p = 0; p < ss->study->npositions; p++) free(ss->rows[p]);
    free(ss->rows);
    free(ss->missing);
    pthread_mutex_destroy(&ss->lock);
    pthread_cond_destroy(&ss->changed);
    memset(ss, 0, sizeof *ss);
}
