/* dosesim merge PARTS... --out FILE: the shards of one study into the file one run of the whole
 * study writes. Each part's side file must name the same study; together the parts must hold
 * every design once (a design found twice must have the same row, as a rerun of a shard gives);
 * each part must hold the rows its side file counts, so a part cut short is noticed. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "diag.h"
#include "outfile.h"
#include "study.h"
#include "study_meta.h"

typedef struct merge {
    size_t designs;
    char **rows;       /* by design index */
    char *header;      /* CSV: the first part's header line */
    int format;
} merge_t;

/* The design index a row starts with ("17,..." or "{\"index\": 17, ..."). */
static int row_index(const char *row, int format, size_t *index)
{
    const char *p = row;
    if (format == STUDY_JSONL) {
        if (strncmp(p, "{\"index\": ", 10) != 0) return -1;
        p += 10;
    }
    char *end;
    errno = 0;
    unsigned long long i = strtoull(p, &end, 10);
    if (end == p || errno != 0 || *end != ',') return -1;
    *index = (size_t)i;
    return 0;
}

static int read_part(merge_t *mg, const char *path, const study_meta_t *meta)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        diag_error("cannot read '%s': %s", path, strerror(errno));
        return -1;
    }
    char *line = NULL;
    size_t capacity = 0, count = 0;
    ssize_t len;
    long number = 0;
    int rc = 0;
    while (rc == 0 && (len = getline(&line, &capacity, f)) > 0) {
        number++;
        if (line[len - 1] != '\n') {
            diag_error("%s:%ld: the last line is cut short", path, number);
            rc = -1;
            break;
        }
        line[len - 1] = '\0';
        if (number == 1 && mg->format == STUDY_CSV) {
            if (mg->header == NULL && (mg->header = strdup(line)) == NULL) rc = -1;
            if (rc == 0 && strcmp(mg->header, line) != 0) {
                diag_error("%s: its columns differ from the first part's", path);
                rc = -1;
            }
            continue;
        }
        size_t index;
        if (row_index(line, mg->format, &index) != 0 || index >= mg->designs) {
            diag_error("%s:%ld: not a row of the study (no design index from 0 to %zu)", path, number,
                       mg->designs - 1);
            rc = -1;
        } else if (mg->rows[index] != NULL) {
            if (strcmp(mg->rows[index], line) != 0) {
                diag_error("%s:%ld: design %zu again, with another row than an earlier part's", path, number, index);
                rc = -1;
            }
        } else if ((mg->rows[index] = strdup(line)) == NULL) {
            diag_error("out of memory");
            rc = -1;
        }
        count++;
    }
    if (rc == 0 && ferror(f)) {
        diag_error("cannot read '%s'", path);
        rc = -1;
    }
    if (rc == 0 && count != meta->rows) {
        diag_error("%s: %zu rows, its side file says %zu: the part is damaged", path, count, meta->rows);
        rc = -1;
    }
    free(line);
    fclose(f);
    return rc;
}

static int check_complete(const merge_t *mg)
{
    size_t missing = 0, first = 0;
    for (size_t i = mg->designs; i-- > 0;)
        if (mg->rows[i] == NULL) missing++, first = i;
    if (missing == 0) return 0;
    diag_error("the parts lack %zu of the study's %zu designs (the first: design %zu); is a shard missing?", missing,
               mg->designs, first);
    return -1;
}

static int write_merged(const merge_t *mg, const study_meta_t *meta, const char *out_path)
{
    char *meta_path = study_meta_path(out_path);
    outfile_t out, side;
    if (meta_path == NULL || outfile_open(&out, out_path) != 0) {
        free(meta_path);
        return EXIT_IO;
    }
    if (outfile_open(&side, meta_path) != 0) {
        outfile_abort(&out);
        free(meta_path);
        return EXIT_IO;
    }
    if (mg->header != NULL) fprintf(out.f, "%s\n", mg->header);
    for (size_t i = 0; i < mg->designs; i++) fprintf(out.f, "%s\n", mg->rows[i]);
    study_meta_rewrite(side.f, meta, 1, 1, mg->designs);
    int rc = EXIT_DONE;
    if (outfile_commit(&out) != 0) {
        outfile_abort(&side);
        rc = EXIT_IO;
    } else if (outfile_commit(&side) != 0) {
        rc = EXIT_IO;
    }
    free(meta_path);
    return rc;
}

static int check_paths(const options_t *o, int *format)
{
    if (o->nparts == 0) {
        diag_error("merge needs the part files: dosesim merge PART... --out FILE");
        return -1;
    }
    if (o->out_path == NULL) {
        diag_error("merge needs --out FILE.csv or --out FILE.jsonl");
        return -1;
    }
    *format = study_format_of(o->out_path);
    if (*format < 0) {
        diag_error("--out '%s': the name must end in .csv or .jsonl", o->out_path);
        return -1;
    }
    for (size_t k = 0; k < o->nparts; k++)
        if (study_format_of(o->parts[k]) != *format) {
            diag_error("'%s': a part of another format than --out '%s'", o->parts[k], o->out_path);
            return -1;
        }
    return 0;
}

int command_merge(const options_t *o)
{
    merge_t mg = {0, NULL, NULL, 0};
    if (check_paths(o, &mg.format) != 0) return EXIT_USAGE;
    study_meta_t first, meta;
    memset(&first, 0, sizeof first);
    int rc = EXIT_DONE;
    for (size_t k = 0; k < o->nparts && rc == EXIT_DONE; k++) {
        char *meta_path = study_meta_path(o->parts[k]);
        if (meta_path == NULL || study_meta_read(meta_path, k == 0 ? &first : &meta) != 0) {
            free(meta_path);
            rc = EXIT_USAGE;
            break;
        }
        free(meta_path);
        const study_meta_t *m = k == 0 ? &first : &meta;
        if (k == 0) {
            mg.designs = first.designs;
            if ((mg.rows = calloc(mg.designs ? mg.designs : 1, sizeof *mg.rows)) == NULL) {
                diag_error("out of memory");
                rc = EXIT_IO;
            }
        } else if (strcmp(meta.study, first.study) != 0 || meta.designs != first.designs) {
            diag_error("'%s' belongs to another study than '%s' (study %s, not %s)", o->parts[k], o->parts[0],
                       meta.study, first.study);
            rc = EXIT_USAGE;
        }
        if (rc == EXIT_DONE && read_part(&mg, o->parts[k], m) != 0) rc = EXIT_USAGE;
        if (k > 0) study_meta_free(&meta);
    }
    if (rc == EXIT_DONE && check_complete(&mg) != 0) rc = EXIT_USAGE;
    if (rc == EXIT_DONE) rc = write_merged(&mg, &first, o->out_path);
    for (size_t i = 0; mg.rows != NULL && i < mg.designs; i++) free(mg.rows[i]);
    free(mg.rows);
    free(mg.header);
    study_meta_free(&first);
    return rc;
}
