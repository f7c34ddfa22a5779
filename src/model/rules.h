/* rules.h - the report of the rules that tie parameters together (validate.c and each drive's
 * validate): every broken rule is reported, naming each parameter involved. */
#ifndef DOSE_MODEL_RULES_H
#define DOSE_MODEL_RULES_H

#include <stddef.h>

typedef struct dose_rule_report {
    char *buf;
    size_t size, used;
    int broken;
} dose_rule_report_t;

void dose_rule_broken(dose_rule_report_t *r, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

#endif /* DOSE_MODEL_RULES_H */
