/* The modelDescription.xml reader of fmi_description.h. */
#include "fmi_description.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_ATTRS 24
#define MAX_DEPTH 16

typedef struct element {
    char name[64];
    int nattrs;
    char keys[MAX_ATTRS][48];
    char values[MAX_ATTRS][512];
} element_t;

static const char *attr(const element_t *e, const char *key)
{
    for (int k = 0; k < e->nattrs; k++)
        if (strcmp(e->keys[k], key) == 0) return e->values[k];
    return NULL;
}

/* src into dst, cut to size (a longer name than the reader keeps is no name the FMUs use) */
static void copy(char *dst, size_t size, const char *src)
{
    size_t n = 0;
    for (; src != NULL && src[n] != '\0' && n + 1 < size; n++) dst[n] = src[n];
    dst[n] = '\0';
}

static void decode(char *out, size_t size, const char *p, size_t n)
{
    static const char *const names[] = {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"};
    static const char chars[] = "&<>\"'";
    size_t w = 0;
    for (size_t i = 0; i < n && w + 1 < size;) {
        int done = 0;
        for (int k = 0; k < 5 && !done; k++) {
            size_t len = strlen(names[k]);
            if (i + len <= n && strncmp(p + i, names[k], len) == 0) out[w++] = chars[k], i += len, done = 1;
        }
        if (!done) out[w++] = p[i++];
    }
    out[w] = '\0';
}

/* One start tag at p (after '<'): name and attributes into *e; returns the end, *self_closing. */
static const char *parse_tag(const char *p, element_t *e, int *self_closing)
{
    memset(e, 0, sizeof *e);
    size_t n = strcspn(p, " \t\r\n/>");
    snprintf(e->name, sizeof e->name, "%.*s", (int)n, p);
    p += n;
    for (;;) {
        p += strspn(p, " \t\r\n");
        if (*p == '/' && p[1] == '>') return *self_closing = 1, p + 2;
        if (*p == '>') return *self_closing = 0, p + 1;
        if (*p == '\0') return NULL;
        size_t k = strcspn(p, "= \t\r\n");
        if (p[k] != '=' || (p[k + 1] != '"' && p[k + 1] != '\'')) return NULL;
        char quote = p[k + 1];
        const char *v = p + k + 2, *end = strchr(v, quote);
        if (end == NULL) return NULL;
        if (e->nattrs < MAX_ATTRS) {
            snprintf(e->keys[e->nattrs], sizeof e->keys[0], "%.*s", (int)k, p);
            decode(e->values[e->nattrs], sizeof e->values[0], v, (size_t)(end - v));
            e->nattrs++;
        }
        p = end + 1;
    }
}

static int boolean(const element_t *e, const char *key)
{
    const char *v = attr(e, key);
    return v != NULL && (strcmp(v, "true") == 0 || strcmp(v, "1") == 0);
}

static void number(const element_t *e, const char *key, int *has, double *x)
{
    const char *v = attr(e, key);
    *has = v != NULL;
    if (v) *x = strtod(v, NULL);
}

/* The type element of a variable (FMI 2.0's child of ScalarVariable, FMI 3.0's variable itself). */
static void read_type(md_variable_t *v, const element_t *e)
{
    copy(v->type, sizeof v->type, e->name);
    copy(v->unit, sizeof v->unit, attr(e, "unit"));
    copy(v->declared_type, sizeof v->declared_type, attr(e, "declaredType"));
    number(e, "start", &v->has_start, &v->start);
    number(e, "min", &v->has_min, &v->min);
    number(e, "max", &v->has_max, &v->max);
}

static void on_element(md_description_t *d, const element_t *e, const char *parent, const char *grandparent)
{
    if (strcmp(e->name, "fmiModelDescription") == 0) {
        copy(d->fmi_version, sizeof d->fmi_version, attr(e, "fmiVersion"));
        copy(d->guid, sizeof d->guid, attr(e, attr(e, "guid") ? "guid" : "instantiationToken")); /* 2.0 : 3.0 */
    } else if (strcmp(e->name, "CoSimulation") == 0) {
        copy(d->model_identifier, sizeof d->model_identifier, attr(e, "modelIdentifier"));
        d->can_handle_variable_step = boolean(e, "canHandleVariableCommunicationStepSize");
        /* (FMI 2.0 spells them FMUstate, FMI 3.0 FMUState) */
        d->can_get_and_set_state = boolean(e, "canGetAndSetFMUstate") || boolean(e, "canGetAndSetFMUState");
        d->can_serialize_state = boolean(e, "canSerializeFMUstate") || boolean(e, "canSerializeFMUState");
    } else if (strcmp(e->name, "File") == 0) {
        d->nsources++;
    } else if (strcmp(e->name, "Unit") == 0 && d->nunits < MD_MAX_UNITS) {
        copy(d->units[d->nunits++], MD_TEXT, attr(e, "name"));
    } else if (strcmp(e->name, "BaseUnit") == 0 && d->nunits > 0) {
        d->unit_has_base[d->nunits - 1] = 1;
    } else if ((strcmp(e->name, "SimpleType") == 0 || strcmp(e->name, "EnumerationType") == 0) &&
               d->ntypes < MD_MAX_TYPES) {
        copy(d->types[d->ntypes++], MD_TEXT, attr(e, "name"));
    } else if (strcmp(e->name, "Item") == 0 && d->ntypes > 0) {
        d->type_items[d->ntypes - 1]++;
    } else if (strcmp(e->name, "DefaultExperiment") == 0) {
        int has;
        number(e, "stepSize", &has, &d->step_size);
        number(e, "stopTime", &has, &d->stop_time);
    } else if ((strcmp(e->name, "ScalarVariable") == 0 || (parent != NULL && strcmp(parent, "ModelVariables") == 0)) &&
               d->nvariables < MD_MAX_VARIABLES) {
        /* FMI 2.0: <ScalarVariable ...><Real .../>; FMI 3.0: <Float64 .../> with everything on it */
        md_variable_t *v = &d->variables[d->nvariables++];
        copy(v->name, sizeof v->name, attr(e, "name"));
        v->vr = (unsigned)strtoul(attr(e, "valueReference") ? attr(e, "valueReference") : "0", NULL, 10);
        copy(v->causality, sizeof v->causality, attr(e, "causality") ? attr(e, "causality") : "local");
        copy(v->variability, sizeof v->variability, attr(e, "variability") ? attr(e, "variability") : "continuous");
        copy(v->initial, sizeof v->initial, attr(e, "initial"));
        if (strcmp(e->name, "ScalarVariable") != 0) read_type(v, e);
    } else if (parent != NULL && strcmp(parent, "ScalarVariable") == 0 && d->nvariables > 0) {
        read_type(&d->variables[d->nvariables - 1], e);
    } else if (parent != NULL && strcmp(parent, "ModelStructure") == 0 &&
               (strcmp(e->name, "Output") == 0 || strcmp(e->name, "InitialUnknown") == 0)) {
        /* FMI 3.0 names them by value reference: as indices, for the same checks as 2.0's */
        unsigned vr = (unsigned)strtoul(attr(e, "valueReference") ? attr(e, "valueReference") : "0", NULL, 10);
        int index = 0;
        for (int k = 0; k < d->nvariables && index == 0; k++)
            if (d->variables[k].vr == vr) index = k + 1;
        const char *deps = attr(e, "dependencies");
        if (strcmp(e->name, "Output") == 0 && d->noutputs < MD_MAX_VARIABLES) {
            d->output_dependencies_empty[d->noutputs] = deps != NULL && deps[0] == '\0';
            d->outputs[d->noutputs++] = index;
        } else if (strcmp(e->name, "InitialUnknown") == 0 && d->ninitial_unknowns < MD_MAX_VARIABLES) {
            d->initial_unknowns[d->ninitial_unknowns++] = index;
        }
    } else if (strcmp(e->name, "Unknown") == 0 && parent != NULL && grandparent != NULL &&
               strcmp(grandparent, "ModelStructure") == 0) {
        int index = atoi(attr(e, "index") ? attr(e, "index") : "0");
        const char *deps = attr(e, "dependencies");
        if (strcmp(parent, "Outputs") == 0 && d->noutputs < MD_MAX_VARIABLES) {
            d->output_dependencies_empty[d->noutputs] = deps != NULL && deps[0] == '\0';
            d->outputs[d->noutputs++] = index;
        } else if (strcmp(parent, "InitialUnknowns") == 0 && d->ninitial_unknowns < MD_MAX_VARIABLES) {
            d->initial_unknowns[d->ninitial_unknowns++] = index;
        }
    }
}

int md_read(const char *path, md_description_t *d, char *err, size_t err_size)
{
    memset(d, 0, sizeof *d);
    FILE *f = fopen(path, "rb");
    if (f == NULL) return snprintf(err, err_size, "%s: cannot open", path), -1;
    static char text[1 << 20];
    size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = '\0';
    char stack[MAX_DEPTH][64];
    int depth = 0;
    for (const char *p = strchr(text, '<'); p != NULL; p = strchr(p, '<')) {
        if (strncmp(p, "<!--", 4) == 0) {
            p = strstr(p, "-->");
            if (p == NULL) return snprintf(err, err_size, "%s: unterminated comment", path), -1;
            continue;
        }
        if (p[1] == '?') {
            p = strstr(p, "?>");
            if (p == NULL) return snprintf(err, err_size, "%s: unterminated declaration", path), -1;
            continue;
        }
        if (p[1] == '/') {
            size_t len = strcspn(p + 2, " >");
            if (depth == 0 || strlen(stack[depth - 1]) != len || strncmp(stack[depth - 1], p + 2, len) != 0)
                return snprintf(err, err_size, "%s: mismatched end tag %.*s", path, (int)len, p + 2), -1;
            depth--;
            p += 2;
            continue;
        }
        element_t e;
        int self_closing;
        const char *end = parse_tag(p + 1, &e, &self_closing);
        if (end == NULL) return snprintf(err, err_size, "%s: malformed tag near %.40s", path, p), -1;
        on_element(d, &e, depth > 0 ? stack[depth - 1] : NULL, depth > 1 ? stack[depth - 2] : NULL);
        if (!self_closing) {
            if (depth == MAX_DEPTH) return snprintf(err, err_size, "%s: nested too deep", path), -1;
            copy(stack[depth++], sizeof stack[0], e.name);
        }
        p = end;
    }
    if (depth != 0) return snprintf(err, err_size, "%s: %d elements not closed", path, depth), -1;
    return 0;
}

const md_variable_t *md_find(const md_description_t *d, const char *name)
{
    for (int k = 0; k < d->nvariables; k++)
        if (strcmp(d->variables[k].name, name) == 0) return &d->variables[k];
    return NULL;
}
