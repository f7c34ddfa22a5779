/* Text into markup and JSON: every string from the user or the library passes through here. */
#ifndef DOSESIM_ESCAPE_H
#define DOSESIM_ESCAPE_H

#include <stdio.h>

/* Text content or attribute value for XML/HTML: & < > " ' escaped. */
void escape_xml(FILE *f, const char *text);
/* A JSON string literal, quotes included. */
void escape_json(FILE *f, const char *text);

#endif
