/* Configuration files: INI-style, sections and keys are the parameter names. */
#ifndef DOSESIM_CONFIG_H
#define DOSESIM_CONFIG_H

#include <stdio.h>

#include "settings.h"

/* Read path: every "key = value" becomes a setting (where = "PATH:LINE"); a top-level
 * "drive = cam|hydraulic" sets *drive (left alone when absent). Values are not checked here:
 * the library checks them when they are applied. Returns EXIT_DONE, or EXIT_USAGE after a
 * one-line message "PATH:LINE: what is wrong" on stderr for each bad line. */
int config_read(const char *path, settings_t *out, int *drive);
/* The same on an open stream, named path in messages (the stream is left open). */
int config_parse(FILE *f, const char *path, settings_t *out, int *drive);

#endif
