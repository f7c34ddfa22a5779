/* The side file is written by this program only, one member a line in a fixed order, so that
 * reading it back needs no JSON parser: a member is found by its line's start. */
#include "study_meta.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "diag.h"
#include "drive.h"
#include "escape.h"
#include "study_rows.h"

char *study_meta_path(const char *out_path)
{
    size_t n = strlen(out_path) + sizeof ".meta.json";
    char *path = malloc(n);
    if (path != NULL) snprintf(path, n, "%s.meta.json", out_path);
    return path;
}

static void shard_lines(FILE *f, size_t shard_k, size_t shard_m, size_t rows)
{
    fprintf(f, "  \"shard\": \"%zu/%zu\",\n  \"rows\": %zu,\n", shard_k, shard_m, rows);
}

void study_meta_write(FILE *f, const study_t *s, size_t shard_k, size_t shard_m, size_t rows)
{
    fprintf(f, "{\n  \"program\": \"dosesim\",\n  \"version\": \"%s\",\n  \"command\": \"sweep\",\n",
            dose_version_string());
    fprintf(f, "  \"study\": \"%s\",\n  \"format\": \"%s\",\n  \"designs\": %zu,\n", s->fingerprint,
            s->format == STUDY_CSV ? "csv" : "jsonl", s->table.ndesigns);
    shard_lines(f, shard_k, shard_m, rows);
    fprintf(f, "  \"drive\": \"%s\",\n  \"config\": ", drive_name(s->base.drive));
    if (s->base.config != NULL)
        escape_json(f, s->base.config);
    else
        fputs("null", f);
    fprintf(f, ",\n  \"cycles\": %ld,\n  \"max_steps\": %llu,\n  \"base\": [", s->cycles,
            (unsigned long long)s->max_steps);
    for (size_t k = 0; k < s->base.settings.count; k++) {
        const setting_t *set = &s->base.settings.items[k];
        fputs(k ? ",\n    {\"name\": " : "\n    {\"name\": ", f);
        escape_json(f, set->name);
        fputs(", \"value\": ", f), escape_json(f, set->value);
        fputs(", \"where\": ", f), escape_json(f, set->where);
        fputc('}', f);
    }
    fputs(s->base.settings.count ? "\n  ],\n  \"varied\": [" : "],\n  \"varied\": [", f);
    for (size_t p = 0; p < s->table.nparams; p++) {
        if (p) fputs(", ", f);
        escape_json(f, s->table.names[p]);
    }
    fputs("],\n  \"columns\": [", f);
    size_t n;
    study_column_t *c = study_columns(s, &n);
    for (size_t k = 0; c != NULL && k < n; k++) {
        fputs(k ? ",\n    {\"name\": " : "\n    {\"name\": ", f);
        escape_json(f, c[k].name);
        fputs(", \"unit\": ", f), escape_json(f, c[k].unit);
        fputc('}', f);
    }
    free(c);
    fputs("\n  ]\n}\n", f);
}

static char *read_all(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) return NULL;
    char *text = NULL;
    size_t size = 0, used = 0;
    for (;;) {
        if (used + 4096 + 1 > size) {
            size = size ? 2 * size : 8192;
            char *grown = realloc(text, size);
            if (grown == NULL) {
                free(text), fclose(f);
                errno = ENOMEM;
                return NULL;
            }
            text = grown;
        }
        size_t n = fread(text + used, 1, 4096, f);
        used += n;
        if (n < 4096) break;
    }
    int failed = ferror(f);
    fclose(f);
    if (failed) {
        free(text);
        errno = EIO;
        return NULL;
    }
    text[used] = '\0';
    return text;
}

/* The value text after `  "key": ` at the start of a line, or NULL. */
static const char *member(const char *text, const char *key)
{
    char start[64];
    snprintf(start, sizeof start, "\n  \"%s\": ", key);
    const char *at = strstr(text, start);
    return at != NULL ? at + strlen(start) : NULL;
}

static int meta_read(const char *path, study_meta_t *m, int quiet)
{
    memset(m, 0, sizeof *m);
    m->text = read_all(path);
    if (m->text == NULL) {
        if (!quiet) diag_error("cannot read '%s': %s", path, strerror(errno));
        return -1;
    }
    const char *study = member(m->text, "study"), *format = member(m->text, "format");
    const char *designs = member(m->text, "designs"), *shard = member(m->text, "shard");
    const char *rows = member(m->text, "rows");
    unsigned long long nd = 0, nr = 0, k = 0, mm = 0;
    int ok = study != NULL && sscanf(study, "\"%16[0-9a-f]\"", m->study) == 1 && strlen(m->study) == 16 &&
             format != NULL && sscanf(format, "\"%7[a-z]\"", m->format) == 1 && designs != NULL &&
             sscanf(designs, "%llu", &nd) == 1 && shard != NULL && sscanf(shard, "\"%llu/%llu\"", &k, &mm) == 2 &&
             rows != NULL && sscanf(rows, "%llu", &nr) == 1 && k >= 1 && k <= mm &&
             strstr(m->text, "\"program\": \"dosesim\"") != NULL && strstr(m->text, "\"command\": \"sweep\"") != NULL;
    if (!ok) {
        if (!quiet) diag_error("'%s' is not the side file of a dosesim sweep", path);
        study_meta_free(m);
        return -1;
    }
    m->designs = (size_t)nd, m->rows = (size_t)nr, m->shard_k = (size_t)k, m->shard_m = (size_t)mm;
    return 0;
}

int study_meta_read(const char *path, study_meta_t *m) { return meta_read(path, m, 0); }

int study_output_complete(const study_t *s)
{
    char *path = study_meta_path(s->out_path);
    study_meta_t m;
    int complete = 0;
    if (path != NULL && meta_read(path, &m, 1) == 0) {
        complete = strcmp(m.study, s->fingerprint) == 0 && m.shard_k == s->shard_k + 1 && m.shard_m == s->shard_m &&
                   m.rows == s->npositions;
        study_meta_free(&m);
    }
    free(path);
    return complete;
}

void study_meta_rewrite(FILE *f, const study_meta_t *m, size_t shard_k, size_t shard_m, size_t rows)
{
    const char *from = strstr(m->text, "\n  \"shard\": ");
    const char *to = strstr(m->text, "\n  \"drive\": ");
    if (from == NULL || to == NULL || to < from) { /* study_meta_read found both */
        fputs(m->text, f);
        return;
    }
    fwrite(m->text, 1, (size_t)(from - m->text) + 1, f);
    shard_lines(f, shard_k, shard_m, rows);
    fputs(to + 1, f);
}

void study_meta_free(study_meta_t *m)
{
    free(m->text);
    m->text = NULL;
}
