/* The commands of dosesim; each returns the program's exit code. */
#ifndef DOSESIM_COMMANDS_H
#define DOSESIM_COMMANDS_H

#include "args.h"

int command_run(const options_t *o);
int command_compare(const options_t *o);
int command_params(const options_t *o);
int command_sweep(const options_t *o);
int command_merge(const options_t *o);
int command_optimize(const options_t *o);
int command_report(const options_t *o);

#endif
