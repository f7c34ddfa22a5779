/* A reader of the modelDescription.xml files the FMUs carry, for the project's own importer
 * (tests/test_fmu.c): the elements and attributes an FMI 2.0 importer needs, read by a small
 * scanner of well-formed XML (elements, attributes, comments, the five predefined entities). */
#ifndef DOSE_TEST_FMI_DESCRIPTION_H
#define DOSE_TEST_FMI_DESCRIPTION_H

#include <stddef.h>

#define MD_MAX_VARIABLES 256
#define MD_MAX_UNITS 64
#define MD_MAX_TYPES 32
#define MD_TEXT 128

typedef struct md_variable {
    char name[MD_TEXT], causality[16], variability[16], initial[16];
    char type[16];                 /* Real, Integer, Enumeration, Boolean, String */
    char declared_type[MD_TEXT], unit[MD_TEXT];
    unsigned vr;
    int has_start, has_min, has_max;
    double start, min, max;
} md_variable_t;

typedef struct md_description {
    char fmi_version[16], guid[64], model_identifier[64];
    int can_handle_variable_step, can_get_and_set_state, can_serialize_state;
    double step_size, stop_time;
    int nvariables;
    md_variable_t variables[MD_MAX_VARIABLES];
    int nunits;
    char units[MD_MAX_UNITS][MD_TEXT];
    int unit_has_base[MD_MAX_UNITS];
    int ntypes;
    char types[MD_MAX_TYPES][MD_TEXT];
    int type_items[MD_MAX_TYPES];
    int noutputs, ninitial_unknowns, nsources;
    int outputs[MD_MAX_VARIABLES], initial_unknowns[MD_MAX_VARIABLES];
    int output_dependencies_empty[MD_MAX_VARIABLES];
} md_description_t;

/* Read path into *d; 0, or -1 with the reason in err. */
int md_read(const char *path, md_description_t *d, char *err, size_t err_size);
/* The variable named name, or NULL. */
const md_variable_t *md_find(const md_description_t *d, const char *name);

#endif
