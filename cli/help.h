/* The usage texts of dosesim and of each command. */
#ifndef DOSESIM_HELP_H
#define DOSESIM_HELP_H

#include <stdio.h>

#include "args.h"

/* Usage of one command (COMMAND_NONE: the program's overview). */
void help_print(FILE *f, command_t command);

#endif
