/* Building a study. Everything a row depends on goes into the fingerprint: the library's
 * version, the drive, every parameter of the base design as the library holds it (so a changed
 * config file counts, however the value was given), the cycles, the step cap, the output format
 * and every design's values. The number of jobs, the shard and the machine do not: they change
 * who computes a row, never what it holds. */
#include "study.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "diag.h"
#include "drive.h"

/* FNV-1a, 64 bits: a name for a study, not a defence against forgery. */
static void fnv_text(uint64_t *h, const char *text)
{
    for (const unsigned char *p = (const unsigned char *)text; *p != '\0'; p++) {
        *h ^= *p;
        *h *= 0x100000001B3ULL;
    }
    *h ^= 0xFF; /* a separator no text contains: "ab","c" differs from "a","bc" */
    *h *= 0x100000001B3ULL;
}

static void fingerprint(study_t *s)
{
    uint64_t h = 0xCBF29CE484222325ULL;
    char text[96];
    fnv_text(&h, "dosesim sweep 1");
    fnv_text(&h, dose_version_string());
    fnv_text(&h, drive_name(s->base.drive));
    snprintf(text, sizeof text, "cycles %ld max_steps %llu format %d", s->cycles, (unsigned long long)s->max_steps,
             (int)s->format);
    fnv_text(&h, text);
    int count = dose_param_count();
    for (int i = 0; i < count; i++) {
        dose_param_info_t p;
        double v = 0.0;
        if (!drive_param_info(i, s->base.drive, &p) || dose_get(s->base.model, p.name, &v) != DOSE_OK) continue;
        snprintf(text, sizeof text, "%.17g", v);
        fnv_text(&h, p.name);
        fnv_text(&h, text);
    }
    const design_table_t *t = &s->table;
    for (size_t k = 0; k < t->nparams; k++) fnv_text(&h, t->names[k]);
    /* the requirements make columns: a resume or a merge with others would mix rows */
    for (size_t k = 0; k < s->req.count; k++) fnv_text(&h, s->req.items[k].text);
    if (s->req.count > 0) {
        snprintf(text, sizeof text, "target %.17g", s->target_dose);
        fnv_text(&h, text);
    }
    for (size_t k = 0; k < t->nvalues; k++) fnv_text(&h, t->pool + t->offsets[k]);
    snprintf(s->fingerprint, sizeof s->fingerprint, "%016llx", (unsigned long long)h);
}

int study_format_of(const char *path)
{
    size_t n = strlen(path);
    if (n > 4 && strcmp(path + n - 4, ".csv") == 0) return STUDY_CSV;
    if (n > 6 && strcmp(path + n - 6, ".jsonl") == 0) return STUDY_JSONL;
    return -1;
}

int study_build(study_t *s, const options_t *o)
{
    memset(s, 0, sizeof *s);
    if (o->out_path == NULL) {
        diag_error("sweep needs --out FILE.csv or --out FILE.jsonl");
        return EXIT_USAGE;
    }
    int format = study_format_of(o->out_path);
    if (format < 0) {
        diag_error("--out '%s': the name must end in .csv or .jsonl (the format of the rows)", o->out_path);
        return EXIT_USAGE;
    }
    s->format = (study_format_t)format;
    s->out_path = o->out_path;
    s->cycles = o->cycles;
    s->max_steps = o->max_steps;
    s->shard_k = (size_t)(o->shard_k - 1), s->shard_m = (size_t)o->shard_m;
    int rc = design_build(&s->base, o->nconfigs ? o->configs[0] : NULL, o->drive, o->overrides, o->noverrides);
    if (rc != EXIT_DONE) return rc;
    if ((rc = design_table_build(&s->table, o, s->base.drive)) != EXIT_DONE) return rc;
    criterion_names_init(&s->names);
    s->target_dose = o->target_dose;
    if (o->require_path != NULL &&
        requirements_read(&s->req, &s->names, o->require_path, isfinite(o->target_dose), s->cycles) != 0)
        return EXIT_USAGE;
    if (s->req.count > STUDY_MAX_REQUIREMENTS) {
        diag_error("--require '%s': %zu requirements; a sweep's rows carry at most %d", o->require_path,
                   s->req.count, (int)STUDY_MAX_REQUIREMENTS);
        return EXIT_USAGE;
    }
    size_t n = s->table.ndesigns;
    s->npositions = n > s->shard_k ? (n - s->shard_k + s->shard_m - 1) / s->shard_m : 0;
    if (s->npositions == 0) {
        diag_error("--shard %zu/%zu: the study has only %zu design%s, none in this part", s->shard_k + 1, s->shard_m,
                   n, n == 1 ? "" : "s");
        return EXIT_USAGE;
    }
    fingerprint(s);
    return EXIT_DONE;
}

size_t study_design_index(const study_t *s, size_t position) { return s->shard_k + position * s->shard_m; }

void study_free(study_t *s)
{
    requirements_free(&s->req);
    design_table_free(&s->table);
    design_free(&s->base);
}
