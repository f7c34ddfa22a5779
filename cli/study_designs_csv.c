/* --designs FILE.csv: one design a row, the columns named by parameter in the first row, as a
 * spreadsheet exports it: a UTF-8 byte-order mark, CRLF line ends, fields in double quotes (""
 * for a quote), a ';' separator (the export of locales whose decimal mark is a comma; the values
 * themselves must still use a '.'), blank lines and white space around fields are all taken.
 * Every row must have a value in every column. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "diag.h"
#include "study_design.h"

typedef struct csv_reader {
    const char *path;
    FILE *f;
    long line;          /* of the record being read */
    char separator;
    char *field;
    size_t len, capacity;
} csv_reader_t;

static int field_put(csv_reader_t *r, int c)
{
    if (r->len + 1 >= r->capacity) {
        size_t capacity = r->capacity ? 2 * r->capacity : 128;
        char *field = realloc(r->field, capacity);
        if (field == NULL) return -1;
        r->field = field, r->capacity = capacity;
    }
    r->field[r->len++] = (char)c;
    r->field[r->len] = '\0';
    return 0;
}

static char *trimmed(char *s)
{
    while (*s == ' ' || *s == '\t') s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t')) s[--n] = '\0';
    return s;
}

/* One field into r->field. Returns 1 when a record continues, 0 at its end, -1 at the end of
 * the file before any character of the record (*at_eof set), -2 on an error (said). */
static int read_field(csv_reader_t *r, int *at_eof, int first_of_record)
{
    r->len = 0;
    if (r->field != NULL) r->field[0] = '\0';
    int quoted = 0, c;
    *at_eof = 0;
    while ((c = getc(r->f)) != EOF) {
        if (quoted) {
            if (c == '"') {
                int next = getc(r->f);
                if (next != '"') {
                    quoted = 0;
                    if (next != EOF) ungetc(next, r->f);
                    continue;
                }
            } else if (c == '\n') {
                r->line++;
            }
        } else if (c == '"') {
            quoted = 1;
            continue;
        } else if (c == r->separator) {
            return 1;
        } else if (c == '\n') {
            r->line++;
            return 0;
        } else if (c == '\r') {
            continue;
        }
        if (field_put(r, c) != 0) {
            diag_error("%s: out of memory", r->path);
            return -2;
        }
    }
    if (quoted) {
        diag_located("%s:%ld: a quoted field is not closed", r->path, r->line);
        return -2;
    }
    if (first_of_record && r->len == 0) {
        *at_eof = 1;
        return -1;
    }
    return 0;
}

/* The separator: ';' if the header has one and no ','. */
static char sniff_separator(FILE *f)
{
    char line[4096];
    long at = ftell(f);
    char sep = ',';
    if (fgets(line, sizeof line, f) != NULL && strchr(line, ';') != NULL && strchr(line, ',') == NULL) sep = ';';
    fseek(f, at, SEEK_SET);
    return sep;
}

static void skip_bom(FILE *f)
{
    unsigned char bom[3];
    size_t n = fread(bom, 1, 3, f);
    if (!(n == 3 && bom[0] == 0xEF && bom[1] == 0xBB && bom[2] == 0xBF)) fseek(f, 0, SEEK_SET);
}

/* Blank lines above the header, counted into r->line. */
static void skip_blank_lines(csv_reader_t *r)
{
    int c;
    long at = ftell(r->f);
    long line = r->line;
    while ((c = getc(r->f)) == ' ' || c == '\t' || c == '\r' || c == '\n') {
        if (c == '\n') line++, at = ftell(r->f);
    }
    fseek(r->f, at, SEEK_SET); /* back to the start of the header's line */
    r->line = line;
}

static int read_header(csv_reader_t *r, design_table_t *t, int drive)
{
    int at_eof, rc;
    do {
        if ((rc = read_field(r, &at_eof, t->nparams == 0)) == -2) return -1;
        if (at_eof) {
            diag_error("%s: no header row (the parameters' names)", r->path);
            return -1;
        }
        char *name = trimmed(r->field ? r->field : (char *)"");
        char where[512];
        snprintf(where, sizeof where, "%s:%ld", r->path, r->line - (rc == 0));
        if (study_check_param(where, name, drive) != 0) return -1;
        for (size_t k = 0; k < t->nparams; k++)
            if (strcmp(t->names[k], name) == 0) {
                diag_located("%s: column '%s' given twice", where, name);
                return -1;
            }
        if (design_table_add_param(t, name) != 0) {
            diag_error("out of memory");
            return -1;
        }
    } while (rc == 1);
    return 0;
}

static int read_rows(csv_reader_t *r, design_table_t *t)
{
    for (;;) {
        long line = r->line;
        size_t nfields = 0;
        int at_eof, rc, blank = 1;
        do {
            if ((rc = read_field(r, &at_eof, nfields == 0)) == -2) return -1;
            if (at_eof) return 0;
            char *value = trimmed(r->field ? r->field : (char *)"");
            if (nfields == 0 && rc == 0 && *value == '\0') break; /* a blank line */
            blank = 0;
            if (nfields == t->nparams) {
                diag_located("%s:%ld: more fields than the header's %zu columns", r->path, line, t->nparams);
                return -1;
            }
            if (*value == '\0') {
                diag_located("%s:%ld: no value for %s", r->path, line, t->names[nfields]);
                return -1;
            }
            if (design_table_add_value(t, value) != 0) {
                diag_error("out of memory");
                return -1;
            }
            nfields++;
        } while (rc == 1);
        if (!blank && nfields < t->nparams) {
            diag_located("%s:%ld: %zu fields, the header has %zu columns", r->path, line, nfields, t->nparams);
            return -1;
        }
        if (t->ndesigns > STUDY_MAX_DESIGNS) {
            diag_error("%s: more than %lu designs", r->path, STUDY_MAX_DESIGNS);
            return -1;
        }
    }
}

int design_table_read_csv(design_table_t *t, const char *path, int drive)
{
    csv_reader_t r = {path, fopen(path, "rb"), 1, ',', NULL, 0, 0};
    if (r.f == NULL) {
        diag_error("--designs '%s': cannot open: %s", path, strerror(errno));
        return EXIT_USAGE;
    }
    skip_bom(r.f);
    skip_blank_lines(&r);
    r.separator = sniff_separator(r.f);
    int rc = read_header(&r, t, drive) == 0 && read_rows(&r, t) == 0 ? EXIT_DONE : EXIT_USAGE;
    if (rc == EXIT_DONE && ferror(r.f)) {
        diag_error("--designs '%s': read error", path);
        rc = EXIT_USAGE;
    }
    if (rc == EXIT_DONE && t->ndesigns == 0) {
        diag_error("--designs '%s': no designs under the header", path);
        rc = EXIT_USAGE;
    }
    fclose(r.f);
    free(r.field);
    return rc;
}
