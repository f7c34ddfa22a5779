#include "study_report.h"
void study_report_write(FILE *f, const study_t *s, const char *title) { (void)f, (void)s, (void)title; }
