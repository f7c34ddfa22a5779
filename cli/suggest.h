/* "Did you mean ...?" for a parameter name that the library does not know. */
#ifndef DOSESIM_SUGGEST_H
#define DOSESIM_SUGGEST_H

/* The known parameter nearest to name (edit distance over the whole dotted name, or the same
 * last part under another section: "delivery_pressure" -> "line.delivery_pressure"), or NULL
 * when none is near enough to be a likely slip. Static storage (the library's table). */
const char *suggest_parameter(const char *name);

#endif
