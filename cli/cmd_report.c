#include "commands.h"
#include "diag.h"
int command_report(const options_t *o) { (void)o; diag_error("report: not yet"); return EXIT_USAGE; }
