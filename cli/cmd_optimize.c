#include "commands.h"
#include "diag.h"
int command_optimize(const options_t *o) { (void)o; diag_error("optimize: not yet"); return EXIT_USAGE; }
