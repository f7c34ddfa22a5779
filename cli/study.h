/* A parameter study: the base design (config file and --set), the table of designs, the cycles
 * and step cap of each, the output and the shard this process computes, and the study's
 * fingerprint, which names it in journals and side files so that a resume or a merge is never
 * fed rows of another study. */
#ifndef DOSESIM_STUDY_H
#define DOSESIM_STUDY_H

#include <stddef.h>
#include <stdint.h>

#include "args.h"
#include "criterion.h"
#include "design.h"
#include "requirements.h"
#include "study_design.h"

typedef enum { STUDY_CSV = 0, STUDY_JSONL = 1 } study_format_t;

typedef struct study {
    design_t base;              /* validated; its settings are applied to every design first */
    design_table_t table;
    long cycles;
    uint64_t max_steps;         /* integration steps one design may take, all cycles together */
    study_format_t format;
    const char *out_path;
    size_t shard_k, shard_m;    /* this process computes designs k, k + m, k + 2m, ... (k 0-based) */
    size_t npositions;          /* designs in the shard */
    char fingerprint[17];       /* 16 hex digits */
    /* --require FILE: a margin column per requirement and `feasible` (cli/study_verdict.h) */
    criterion_names_t names;
    requirements_t req;         /* count 0: no --require */
    double target_dose;         /* --target-dose, m^3; NaN when not given */
} study_t;

/* The most requirements a sweep's rows carry (the margins are kept per design). */
enum { STUDY_MAX_REQUIREMENTS = 32 };

/* Build the study of a sweep's options. Returns EXIT_DONE, or EXIT_USAGE after a message. */
int study_build(study_t *s, const options_t *o);
/* The design index of the position-th design of the shard. */
size_t study_design_index(const study_t *s, size_t position);
/* The format an output path asks for (.csv or .jsonl); -1 for neither. */
int study_format_of(const char *path);
void study_free(study_t *s);

#endif
