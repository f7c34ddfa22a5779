/* The INI reader. The format (docs/dosesim.md, "Configuration files"):
 *
 *     # comment            ; comment too
 *     drive = cam          (top level, before any section)
 *     [dispenser]
 *     bore = 0.02          # the parameter dispenser.bore, in SI units
 *     [cam]
 *     law = poly7          # enumerations take their labels
 *     cycle.t_max = 5      (a key with a dot is a full parameter name, in a section or not)
 *
 * A comment may also follow a value after white space. A parameter given twice in one file is
 * an error: the second line is more likely a slip than an intended override. */
#include "config.h"

#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "diag.h"
#include "drive.h"

enum { NAME_MAX_LEN = 128 };

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t') s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' || s[n - 1] == '\n')) s[--n] = '\0';
    return s;
}

/* A comment after a value starts with # or ; that follows white space. */
static void cut_trailing_comment(char *value)
{
    for (char *p = value; *p != '\0'; p++)
        if ((*p == '#' || *p == ';') && p > value && (p[-1] == ' ' || p[-1] == '\t')) {
            *p = '\0';
            return;
        }
}

static int is_name(const char *s)
{
    if (*s == '\0') return 0;
    for (; *s != '\0'; s++)
        if (!(isalnum((unsigned char)*s) || *s == '_' || *s == '.')) return 0;
    return 1;
}

typedef struct reader {
    const char *path;
    long line;
    char section[NAME_MAX_LEN];
    size_t first_setting; /* settings of this file start here (duplicate check) */
    int *drive;
    long drive_line;
    int in_bad_section; /* the last [section] line was wrong: its keys are skipped, not guessed */
} reader_t;

static int parse_section(reader_t *r, char *text)
{
    char *close = strchr(text, ']');
    char *rest = close != NULL ? trim(close + 1) : NULL;
    if (close == NULL || (*rest != '\0' && *rest != '#' && *rest != ';')) {
        diag_located("%s:%ld: expected '[section]'", r->path, r->line);
        r->in_bad_section = 1;
        return -1;
    }
    *close = '\0';
    char *name = trim(text + 1);
    if (!is_name(name) || strchr(name, '.') != NULL || strlen(name) >= sizeof r->section) {
        diag_located("%s:%ld: [%s]: a section is the first part of parameter names, e.g. [dispenser]", r->path,
                     r->line, name);
        r->in_bad_section = 1;
        return -1;
    }
    strcpy(r->section, name);
    r->in_bad_section = 0;
    return 0;
}

static int parse_drive(reader_t *r, const char *value)
{
    if (r->drive_line > 0) {
        diag_located("%s:%ld: drive given twice (first on line %ld)", r->path, r->line, r->drive_line);
        return -1;
    }
    int drive = drive_parse(value);
    if (drive < 0) {
        char names[128];
        diag_located("%s:%ld: drive = '%s': expected %s", r->path, r->line, value, drive_names(names, sizeof names));
        return -1;
    }
    *r->drive = drive;
    r->drive_line = r->line;
    return 0;
}

static int parse_assignment(reader_t *r, char *text, settings_t *out)
{
    char *eq = strchr(text, '=');
    if (eq == NULL) {
        diag_located("%s:%ld: expected 'key = value', '[section]' or a comment", r->path, r->line);
        return -1;
    }
    *eq = '\0';
    char *key = trim(text);
    char *value = eq + 1;
    cut_trailing_comment(value);
    value = trim(value);
    if (!is_name(key)) {
        diag_located("%s:%ld: '%s' is not a parameter name", r->path, r->line, key);
        return -1;
    }
    if (r->section[0] == '\0' && strcmp(key, "drive") == 0) return parse_drive(r, value);
    if (r->in_bad_section) return 0; /* already reported at its [section] line */

    char name[2 * NAME_MAX_LEN + 2];
    if (r->section[0] != '\0' && strchr(key, '.') == NULL)
        snprintf(name, sizeof name, "%s.%s", r->section, key);
    else
        snprintf(name, sizeof name, "%s", key);
    for (size_t k = r->first_setting; k < out->count; k++)
        if (strcmp(out->items[k].name, name) == 0) {
            diag_located("%s:%ld: %s given twice (first on %s)", r->path, r->line, name, out->items[k].where);
            return -1;
        }
    char where[1024];
    snprintf(where, sizeof where, "%s:%ld", r->path, r->line);
    if (settings_add(out, name, value, where, 1) != 0) {
        diag_error("out of memory");
        return -1;
    }
    return 0;
}

int config_read(const char *path, settings_t *out, int *drive)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        diag_error("cannot read '%s': %s", path, strerror(errno));
        return EXIT_USAGE;
    }
    int rc = config_parse(f, path, out, drive);
    fclose(f);
    return rc;
}

int config_parse(FILE *f, const char *path, settings_t *out, int *drive)
{
    reader_t r = {path, 0, "", out->count, drive, 0, 0};
    errno = 0;
    char *buf = NULL;
    size_t cap = 0;
    int rc = 0;
    ssize_t len;
    /* every bad line is reported, not only the first */
    while ((len = getline(&buf, &cap, f)) >= 0) {
        r.line++;
        char *text = buf;
        if (strlen(buf) != (size_t)len) { /* the line would end at the NUL, unseen */
            diag_located("%s:%ld: a NUL byte in the line (not a text file?)", path, r.line);
            rc = -1;
            continue;
        }
        if (r.line == 1 && strncmp(text, "\xef\xbb\xbf", 3) == 0) text += 3; /* UTF-8 byte-order mark */
        text = trim(text);
        if (*text == '\0' || *text == '#' || *text == ';') continue;
        if ((*text == '[' ? parse_section(&r, text) : parse_assignment(&r, text, out)) != 0) rc = -1;
    }
    /* getline returns -1 at the end of the file and on a failure alike (a read error, no memory
     * for a long line): only the end of the file is the end of the configuration. */
    if (!feof(f)) {
        diag_error("cannot read '%s': %s", path, strerror(errno != 0 ? errno : EIO));
        rc = -1;
    }
    free(buf);
    return rc == 0 ? EXIT_DONE : EXIT_USAGE;
}
