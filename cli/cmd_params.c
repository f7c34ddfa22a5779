/* dosesim params: the parameter table, the one source every other interface reads. */
#include <stdio.h>

#include "commands.h"
#include "diag.h"
#include "json.h"
#include "table.h"

int command_params(const options_t *o)
{
    if (o->json)
        json_params(stdout, o->drive);
    else
        table_params(stdout, o->drive);
    return EXIT_DONE; /* main says whether stdout could be written */
}
