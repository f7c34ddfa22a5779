/*
 * test_fmu3.c - the FMI 3.0 FMUs of `make fmu` (build/libdose-DRIVE-fmi3.fmu) through the
 * project's own importer: the descriptions and build descriptions against the standard's schemas
 * (xmllint; $FMI_SCHEMA_DIR, else ../shared/fmi from the project's root) and what the schemas
 * cannot check; the exports; the standard's sequence, whose outputs are the FMI 2.0 FMU's to the
 * bit (one implementation under both interfaces); FMU states replayed; the bad calls.
 */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../fmu/fmi2_api.h"
#include "../fmu/fmi3_api.h"
#include "dose.h"
#include "fmi_description.h"
#include "test_util.h"

static char fmu_directory[512];

typedef struct api3 {
    fmi3Instance (*InstantiateCoSimulation)(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean, fmi3Boolean,
                                            fmi3Boolean, const fmi3ValueReference[], size_t, fmi3InstanceEnvironment,
                                            fmi3LogMessageCallback, fmi3IntermediateUpdateCallback);
    fmi3Instance (*InstantiateModelExchange)(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean,
                                             fmi3InstanceEnvironment, fmi3LogMessageCallback);
    void (*FreeInstance)(fmi3Instance);
    fmi3Status (*EnterInitializationMode)(fmi3Instance, fmi3Boolean, fmi3Float64, fmi3Float64, fmi3Boolean, fmi3Float64);
    fmi3Status (*ExitInitializationMode)(fmi3Instance);
    fmi3Status (*EnterEventMode)(fmi3Instance);
    fmi3Status (*Terminate)(fmi3Instance);
    fmi3Status (*Reset)(fmi3Instance);
    fmi3Status (*GetFloat64)(fmi3Instance, const fmi3ValueReference[], size_t, fmi3Float64[], size_t);
    fmi3Status (*SetFloat64)(fmi3Instance, const fmi3ValueReference[], size_t, const fmi3Float64[], size_t);
    fmi3Status (*GetInt32)(fmi3Instance, const fmi3ValueReference[], size_t, fmi3Int32[], size_t);
    fmi3Status (*GetInt64)(fmi3Instance, const fmi3ValueReference[], size_t, fmi3Int64[], size_t);
    fmi3Status (*SetInt64)(fmi3Instance, const fmi3ValueReference[], size_t, const fmi3Int64[], size_t);
    fmi3Status (*GetFMUState)(fmi3Instance, fmi3FMUState *);
    fmi3Status (*SetFMUState)(fmi3Instance, fmi3FMUState);
    fmi3Status (*FreeFMUState)(fmi3Instance, fmi3FMUState *);
    fmi3Status (*SerializedFMUStateSize)(fmi3Instance, fmi3FMUState, size_t *);
    fmi3Status (*SerializeFMUState)(fmi3Instance, fmi3FMUState, fmi3Byte[], size_t);
    fmi3Status (*DeserializeFMUState)(fmi3Instance, const fmi3Byte[], size_t, fmi3FMUState *);
    fmi3Status (*DoStep)(fmi3Instance, fmi3Float64, fmi3Float64, fmi3Boolean, fmi3Boolean *, fmi3Boolean *,
                         fmi3Boolean *, fmi3Float64 *);
    const char *(*GetVersion)(void);
} api3_t;

/* the few FMI 2.0 calls the comparison needs */
typedef struct api2 {
    fmi2Component (*Instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String, const fmi2CallbackFunctions *,
                                 fmi2Boolean, fmi2Boolean);
    void (*FreeInstance)(fmi2Component);
    fmi2Status (*SetupExperiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real);
    fmi2Status (*EnterInitializationMode)(fmi2Component);
    fmi2Status (*ExitInitializationMode)(fmi2Component);
    fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
    fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference[], size_t, fmi2Real[]);
    fmi2Status (*GetInteger)(fmi2Component, const fmi2ValueReference[], size_t, fmi2Integer[]);
} api2_t;

typedef struct log_record {
    int count;
    fmi3Status status;
    char message[2048];
} log_record_t;

typedef struct unpacked {
    char dir[256], description[600], binary[600];
    md_description_t md;
    void *so;
} unpacked_t;

/* one FMU of each version per drive of the library (make fmu lists them through dose_drive_count) */
enum { MAX_DRIVES = 16 };
static unpacked_t fmu3[MAX_DRIVES], fmu2[MAX_DRIVES];
static api3_t f3[MAX_DRIVES];
static api2_t f2[MAX_DRIVES];
static int ndrives;

static const char *drive_name(int drive)
{
    dose_drive_info_t info = {.size = sizeof info};
    assert_int_equal(dose_drive_info(drive, &info), DOSE_OK);
    return info.name;
}
static log_record_t log3;

static void logger3(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message)
{
    (void)category;
    log_record_t *r = env;
    snprintf(r->message, sizeof r->message, "%s", message);
    r->status = status;
    r->count++;
}

static void logger2(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                    fmi2String message, ...)
{
    (void)env, (void)instance, (void)status, (void)category, (void)message;
}

static int unpack(unpacked_t *u, const char *archive_name, const char *platform)
{
    char archive[700], command[1500], err[300];
    snprintf(archive, sizeof archive, "%s/%s", fmu_directory, archive_name);
    snprintf(u->dir, sizeof u->dir, "/tmp/test_fmu3_XXXXXX");
    if (mkdtemp(u->dir) == NULL) return -1;
    snprintf(command, sizeof command, "unzip -q -o '%s' -d '%s'", archive, u->dir);
    if (system(command) != 0) return fprintf(stderr, "test_fmu3: cannot unzip %s\n", archive), -1;
    snprintf(u->description, sizeof u->description, "%s/modelDescription.xml", u->dir);
    if (md_read(u->description, &u->md, err, sizeof err) != 0) return fprintf(stderr, "test_fmu3: %s\n", err), -1;
    snprintf(u->binary, sizeof u->binary, "%s/binaries/%s/%s.so", u->dir, platform, u->md.model_identifier);
    u->so = dlopen(u->binary, RTLD_NOW | RTLD_LOCAL);
    if (u->so == NULL) return fprintf(stderr, "test_fmu3: dlopen: %s\n", dlerror()), -1;
    return 0;
}

#define LOAD(api, so, prefix, name) (*(void **)(&(api)->name) = dlsym((so), prefix #name), assert_non_null((api)->name))

static int setup(void **state)
{
    (void)state;
    ndrives = dose_drive_count();
    if (ndrives < 2 || ndrives > MAX_DRIVES) return fprintf(stderr, "test_fmu3: %d drives\n", ndrives), -1;
    for (int d = 0; d < ndrives; d++) {
        const char *name = drive_name(d);
        char archive[64];
        snprintf(archive, sizeof archive, "libdose-%s-fmi3.fmu", name);
        if (unpack(&fmu3[d], archive, "x86_64-linux") != 0) return -1;
        snprintf(archive, sizeof archive, "libdose-%s.fmu", name);
        if (unpack(&fmu2[d], archive, "linux64") != 0) return -1;
        void *so = fmu3[d].so;
        api3_t *a = &f3[d];
        LOAD(a, so, "fmi3", InstantiateCoSimulation); LOAD(a, so, "fmi3", InstantiateModelExchange);
        LOAD(a, so, "fmi3", FreeInstance); LOAD(a, so, "fmi3", EnterInitializationMode);
        LOAD(a, so, "fmi3", ExitInitializationMode); LOAD(a, so, "fmi3", EnterEventMode); LOAD(a, so, "fmi3", Terminate);
        LOAD(a, so, "fmi3", Reset); LOAD(a, so, "fmi3", GetFloat64); LOAD(a, so, "fmi3", SetFloat64);
        LOAD(a, so, "fmi3", GetInt32); LOAD(a, so, "fmi3", GetInt64); LOAD(a, so, "fmi3", SetInt64);
        LOAD(a, so, "fmi3", GetFMUState); LOAD(a, so, "fmi3", SetFMUState); LOAD(a, so, "fmi3", FreeFMUState);
        LOAD(a, so, "fmi3", SerializedFMUStateSize); LOAD(a, so, "fmi3", SerializeFMUState);
        LOAD(a, so, "fmi3", DeserializeFMUState); LOAD(a, so, "fmi3", DoStep); LOAD(a, so, "fmi3", GetVersion);
        api2_t *b = &f2[d];
        so = fmu2[d].so;
        LOAD(b, so, "fmi2", Instantiate); LOAD(b, so, "fmi2", FreeInstance); LOAD(b, so, "fmi2", SetupExperiment);
        LOAD(b, so, "fmi2", EnterInitializationMode); LOAD(b, so, "fmi2", ExitInitializationMode);
        LOAD(b, so, "fmi2", DoStep); LOAD(b, so, "fmi2", GetReal); LOAD(b, so, "fmi2", GetInteger);
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    unpacked_t *all[] = {&fmu3[0], &fmu3[1], &fmu2[0], &fmu2[1]};
    for (size_t k = 0; k < 4; k++) {
        if (all[k]->so) dlclose(all[k]->so);
        if (strncmp(all[k]->dir, "/tmp/test_fmu3_", 15) == 0) {
            char command[400];
            snprintf(command, sizeof command, "rm -rf '%s'", all[k]->dir);
            if (system(command) != 0) fprintf(stderr, "test_fmu3: could not remove %s\n", all[k]->dir);
        }
    }
    return 0;
}

static unsigned vr_of(const md_description_t *md, const char *name)
{
    const md_variable_t *v = md_find(md, name);
    if (v == NULL) fail_msg("no variable %s", name);
    return v->vr;
}

static fmi3Instance instantiate(int d)
{
    fmi3Instance c = f3[d].InstantiateCoSimulation("fmi3", fmu3[d].md.guid, NULL, fmi3False, fmi3False, fmi3False,
                                                   fmi3False, NULL, 0, &log3, logger3, NULL);
    assert_non_null(c);
    return c;
}

static fmi3Instance initialized(int d)
{
    fmi3Instance c = instantiate(d);
    assert_int_equal(f3[d].EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0), fmi3OK);
    assert_int_equal(f3[d].ExitInitializationMode(c), fmi3OK);
    return c;
}

static fmi3Status step3(int d, fmi3Instance c, double t, double h)
{
    fmi3Boolean event = fmi3True, terminate = fmi3True, early = fmi3True;
    double reached = -1.0;
    fmi3Status s = f3[d].DoStep(c, t, h, fmi3True, &event, &terminate, &early, &reached);
    if (s == fmi3OK) {
        assert_false(event);
        assert_false(terminate);
        assert_false(early);
        assert_true(reached == t + h || fabs(reached - (t + h)) <= 1e-12 * (1.0 + t));
    }
    return s;
}

/* Every output (as doubles) of the FMI 3.0 instance; Int32 by fmi3GetInt32, enumerations by Int64. */
static int outputs3(int d, fmi3Instance c, double *out)
{
    const md_description_t *md = &fmu3[d].md;
    int n = 0;
    for (int k = 0; k < md->nvariables; k++) {
        const md_variable_t *v = &md->variables[k];
        if (strcmp(v->causality, "output") != 0) continue;
        if (strcmp(v->type, "Float64") == 0) {
            assert_int_equal(f3[d].GetFloat64(c, &v->vr, 1, &out[n], 1), fmi3OK);
        } else if (strcmp(v->type, "Int32") == 0) {
            fmi3Int32 i;
            assert_int_equal(f3[d].GetInt32(c, &v->vr, 1, &i, 1), fmi3OK);
            out[n] = i;
        } else {
            fmi3Int64 i;
            assert_int_equal(f3[d].GetInt64(c, &v->vr, 1, &i, 1), fmi3OK);
            out[n] = (double)i;
        }
        n++;
    }
    return n;
}

/* The same outputs of the FMI 2.0 FMU, by name. */
static int outputs2(int d, fmi2Component c, double *out)
{
    const md_description_t *md3 = &fmu3[d].md, *md2 = &fmu2[d].md;
    int n = 0;
    for (int k = 0; k < md3->nvariables; k++) {
        const md_variable_t *v = &md3->variables[k];
        if (strcmp(v->causality, "output") != 0) continue;
        const md_variable_t *w = md_find(md2, v->name);
        assert_non_null(w);
        if (strcmp(w->type, "Real") == 0) {
            assert_int_equal(f2[d].GetReal(c, &w->vr, 1, &out[n]), fmi2OK);
        } else {
            int i;
            assert_int_equal(f2[d].GetInteger(c, &w->vr, 1, &i), fmi2OK);
            out[n] = i;
        }
        n++;
    }
    return n;
}

static void test_descriptions_validate_against_the_schemas(void **state)
{
    (void)state;
    const char *dir = getenv("FMI_SCHEMA_DIR") ? getenv("FMI_SCHEMA_DIR") : "../shared/fmi";
    char model_schema[600], build_schema[600];
    snprintf(model_schema, sizeof model_schema, "%s/fmi3/fmi3ModelDescription.xsd", dir);
    snprintf(build_schema, sizeof build_schema, "%s/fmi3/fmi3BuildDescription.xsd", dir);
    if (access(model_schema, R_OK) != 0 || access(build_schema, R_OK) != 0) {
        printf("test_fmu3: SKIPPED the schema check: no %s (set FMI_SCHEMA_DIR to the directory with fmi2/ and fmi3/)\n",
               model_schema);
        skip();
    }
    for (int d = 0; d < ndrives; d++) {
        char command[1600];
        snprintf(command, sizeof command, "xmllint --noout --schema '%s' '%s'", model_schema, fmu3[d].description);
        assert_int_equal(system(command), 0);
        snprintf(command, sizeof command, "xmllint --noout --schema '%s' '%.255s/sources/buildDescription.xml'",
                 build_schema, fmu3[d].dir);
        assert_int_equal(system(command), 0);
    }
}

static void test_descriptions_are_consistent_with_the_fmi2_ones(void **state)
{
    (void)state;
    for (int d = 0; d < ndrives; d++) {
        const md_description_t *md = &fmu3[d].md, *md2 = &fmu2[d].md;
        assert_string_equal(md->fmi_version, "3.0");
        assert_true(md->can_handle_variable_step && md->can_get_and_set_state && md->can_serialize_state);
        assert_int_equal(md->nvariables, md2->nvariables);
        int outputs = 0;
        for (int k = 0; k < md->nvariables; k++) {
            const md_variable_t *v = &md->variables[k], *w = md_find(md2, v->name);
            if (w == NULL) fail_msg("%s: not in the FMI 2.0 FMU", v->name);
            /* the same variable: value reference, causality, variability, start, bounds, unit */
            assert_int_equal(v->vr, w->vr);
            assert_string_equal(v->causality, w->causality);
            assert_string_equal(v->variability, w->variability);
            assert_int_equal(v->has_start, w->has_start);
            if (v->has_start) assert_true(v->start == w->start);
            assert_string_equal(v->unit, w->unit);
            assert_string_equal(v->type, strcmp(w->type, "Real") == 0 ? "Float64" : strcmp(w->type, "Integer") == 0 ? "Int32" : "Enumeration");
            for (int j = 0; j < k; j++)
                if (md->variables[j].vr == v->vr) fail_msg("%s and %s share %u", md->variables[j].name, v->name, v->vr);
            if (v->has_start && v->has_min) assert_true(v->start >= v->min);
            if (v->has_start && v->has_max) assert_true(v->start <= v->max);
            if (strcmp(v->causality, "output") == 0) outputs++;
            if (strcmp(v->causality, "output") == 0 || strcmp(v->causality, "independent") == 0) assert_false(v->has_start);
        }
        assert_int_equal(md->noutputs, outputs);
        assert_int_equal(md->ninitial_unknowns, outputs);
        for (int k = 0; k < md->noutputs; k++) {
            assert_true(md->outputs[k] >= 1);
            assert_string_equal(md->variables[md->outputs[k] - 1].causality, "output");
            assert_true(md->output_dependencies_empty[k]);
        }
        assert_string_equal(md->guid, md2->guid); /* one digest of the same variables */
    }
}

static void test_binary_exports_only_fmi3_functions(void **state)
{
    (void)state;
    for (int d = 0; d < ndrives; d++) {
        char command[800], line[256];
        snprintf(command, sizeof command, "nm -D --defined-only '%s' | awk '$2 ~ /^[TDBRVW]$/ {print $3}'", fmu3[d].binary);
        FILE *p = popen(command, "r");
        assert_non_null(p);
        int n = 0;
        while (fgets(line, sizeof line, p) != NULL) {
            if (strncmp(line, "fmi3", 4) != 0) fail_msg("exports %s", line);
            n++;
        }
        assert_int_equal(pclose(p), 0);
        assert_int_equal(n, 64); /* the common functions and those of co-simulation */
        assert_string_equal(f3[d].GetVersion(), "3.0");
    }
}

/* 2 s at 1 ms: every output after every step is the FMI 2.0 FMU's, to the bit. */
static void test_outputs_are_the_fmi2_fmus_to_the_bit(void **state)
{
    (void)state;
    for (int d = 0; d < ndrives; d++) {
        fmi3Instance c3 = initialized(d);
        fmi2CallbackFunctions cb = {logger2, calloc, free, NULL, NULL};
        fmi2Component c2 = f2[d].Instantiate("fmi2", fmi2CoSimulation, fmu2[d].md.guid, NULL, &cb, fmi2False, fmi2False);
        assert_non_null(c2);
        assert_int_equal(f2[d].SetupExperiment(c2, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
        assert_int_equal(f2[d].EnterInitializationMode(c2), fmi2OK);
        assert_int_equal(f2[d].ExitInitializationMode(c2), fmi2OK);
        double a[MD_MAX_VARIABLES], b[MD_MAX_VARIABLES], t = 0.0;
        for (int k = 0; k < 2000; k++) {
            assert_int_equal(step3(d, c3, t, 1e-3), fmi3OK);
            assert_int_equal(f2[d].DoStep(c2, t, 1e-3, fmi2True), fmi2OK);
            t += 1e-3;
            int n = outputs3(d, c3, a);
            assert_int_equal(outputs2(d, c2, b), n);
            assert_memory_equal(a, b, sizeof(double) * (size_t)n);
        }
        fmi3Int32 cycles = 0;
        unsigned vr = vr_of(&fmu3[d].md, "cycles");
        assert_int_equal(f3[d].GetInt32(c3, &vr, 1, &cycles, 1), fmi3OK);
        assert_true(cycles >= 1);
        assert_int_equal(f3[d].Terminate(c3), fmi3OK);
        f3[d].FreeInstance(c3);
        f2[d].FreeInstance(c2);
    }
}

/* An instance under the built-in controller (controller = 0) or an external one (1: the master
 * holds u = 1, dose_step carries the integration on from step to step). */
static fmi3Instance initialized_under(int d, fmi3Int64 controller)
{
    if (controller == 0) return initialized(d);
    fmi3Instance c = instantiate(d);
    unsigned vr_controller = vr_of(&fmu3[d].md, "controller"), vr_u = vr_of(&fmu3[d].md, "u");
    const fmi3Float64 u = 1.0;
    assert_int_equal(f3[d].SetInt64(c, &vr_controller, 1, &controller, 1), fmi3OK);
    assert_int_equal(f3[d].EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0), fmi3OK);
    assert_int_equal(f3[d].ExitInitializationMode(c), fmi3OK);
    assert_int_equal(f3[d].SetFloat64(c, &vr_u, 1, &u, 1), fmi3OK);
    return c;
}

/* Under either controller the run from a state set back repeats bit for bit (under an external
 * one the FMU state holds the integrator's continuation between the steps too). */
static void test_states_replay_bit_for_bit(void **state)
{
    (void)state;
    enum { STEPS = 600 };
    for (int d = 0; d < ndrives; d++)
      for (fmi3Int64 controller = 0; controller <= 1; controller++) {
        fmi3Instance c = initialized_under(d, controller);
        double t = 0.0;
        for (int k = 0; k < 500; k++, t += 1e-3) assert_int_equal(step3(d, c, t, 1e-3), fmi3OK);
        fmi3FMUState saved = NULL, restored = NULL;
        assert_int_equal(f3[d].GetFMUState(c, &saved), fmi3OK);
        size_t size = 0;
        assert_int_equal(f3[d].SerializedFMUStateSize(c, saved, &size), fmi3OK);
        fmi3Byte *bytes = malloc(size);
        assert_non_null(bytes);
        assert_int_equal(f3[d].SerializeFMUState(c, saved, bytes, size), fmi3OK);
        static double a[STEPS][MD_MAX_VARIABLES], b[STEPS][MD_MAX_VARIABLES];
        double t0 = t;
        int n = 0;
        for (int k = 0; k < STEPS; k++, t += 1e-3) {
            assert_int_equal(step3(d, c, t, 1e-3), fmi3OK);
            n = outputs3(d, c, a[k]);
        }
        assert_int_equal(f3[d].DeserializeFMUState(c, bytes, size, &restored), fmi3OK);
        assert_int_equal(f3[d].SetFMUState(c, restored), fmi3OK);
        t = t0;
        for (int k = 0; k < STEPS; k++, t += 1e-3) {
            assert_int_equal(step3(d, c, t, 1e-3), fmi3OK);
            assert_int_equal(outputs3(d, c, b[k]), n);
            assert_memory_equal(a[k], b[k], sizeof(double) * (size_t)n);
        }
        assert_int_equal(f3[d].FreeFMUState(c, &saved), fmi3OK);
        assert_int_equal(f3[d].FreeFMUState(c, &restored), fmi3OK);
        f3[d].FreeInstance(c);
        free(bytes);
    }
}

#define ASSERT_REFUSED(call, text)                                                           \
    do {                                                                                     \
        int count_before = log3.count;                                                       \
        assert_int_equal((call), fmi3Error);                                                 \
        assert_true(log3.count > count_before);                                              \
        if (strstr(log3.message, (text)) == NULL)                                            \
            fail_msg("logged \"%s\", expected it to say \"%s\"", log3.message, text);       \
    } while (0)

static void test_bad_calls_are_refused(void **state)
{
    (void)state;
    for (int d = 0; d < ndrives; d++) {
        const md_description_t *md = &fmu3[d].md;
        api3_t *f = &f3[d];
        fmi3Boolean e, t, r;
        double reached, x = 0.0;
        fmi3Int32 i32 = 0;
        fmi3Int64 i64 = 0;
        unsigned vr_p = vr_of(md, "p_disp"), vr_mode = vr_of(md, "mode"), unknown = 123456u;
        assert_int_equal(f->DoStep(NULL, 0.0, 1e-3, fmi3True, &e, &t, &r, &reached), fmi3Error);
        f->FreeInstance(NULL);
        assert_null(f->InstantiateCoSimulation("x", "{bad}", NULL, fmi3False, fmi3False, fmi3False, fmi3False, NULL, 0,
                                               &log3, logger3, NULL));
        assert_non_null(strstr(log3.message, "is not this FMU's"));
        assert_null(f->InstantiateCoSimulation("x", md->guid, NULL, fmi3False, fmi3False, fmi3True, fmi3False, NULL, 0,
                                               &log3, logger3, NULL));
        assert_non_null(strstr(log3.message, "no event mode"));
        assert_null(f->InstantiateModelExchange("x", md->guid, NULL, fmi3False, fmi3False, &log3, logger3));

        fmi3Instance c = instantiate(d);
        ASSERT_REFUSED(f->DoStep(c, 0.0, 1e-3, fmi3True, &e, &t, &r, &reached), "not allowed in state instantiated");
        assert_int_equal(f->Reset(c), fmi3OK);
        assert_int_equal(f->EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0), fmi3OK);
        assert_int_equal(f->ExitInitializationMode(c), fmi3OK);
        ASSERT_REFUSED(f->GetInt32(c, &vr_mode, 1, &i32, 1), "is an Enumeration (Int64)");
        assert_int_equal(f->Reset(c), fmi3OK);
        assert_int_equal(f->EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0), fmi3OK);
        assert_int_equal(f->ExitInitializationMode(c), fmi3OK);
        assert_int_equal(f->GetInt64(c, &vr_mode, 1, &i64, 1), fmi3OK);
        dose_model_t *m = dose_model_new(d); /* the library's initial mode of the drive */
        dose_state_t s0 = {.size = sizeof s0};
        assert_int_equal(dose_get_state(m, &s0), DOSE_OK);
        dose_model_free(m);
        assert_int_equal(i64, s0.mode);
        ASSERT_REFUSED(f->GetFloat64(c, &vr_p, 1, &x, 2), "nValues = 2");
        assert_int_equal(f->Reset(c), fmi3OK);
        assert_int_equal(f->EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0), fmi3OK);
        assert_int_equal(f->ExitInitializationMode(c), fmi3OK);
        ASSERT_REFUSED(f->GetFloat64(c, &unknown, 1, &x, 1), "value reference 123456");
        assert_int_equal(f->Reset(c), fmi3OK);
        assert_int_equal(f->EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0), fmi3OK);
        assert_int_equal(f->ExitInitializationMode(c), fmi3OK);
        unsigned vr_stroke = vr_of(md, "plunger.stroke");
        double stroke = 0.03;
        ASSERT_REFUSED(f->SetFloat64(c, &vr_stroke, 1, &stroke, 1), "fixed parameter");
        assert_int_equal(f->Reset(c), fmi3OK);
        assert_int_equal(f->EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0), fmi3OK);
        assert_int_equal(f->ExitInitializationMode(c), fmi3OK);
        ASSERT_REFUSED(f->DoStep(c, 0.0, 1e-3, fmi3True, NULL, &t, &r, &reached), "is NULL");
        assert_int_equal(f->Reset(c), fmi3OK);
        assert_int_equal(f->EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0), fmi3OK);
        assert_int_equal(f->ExitInitializationMode(c), fmi3OK);
        ASSERT_REFUSED(f->EnterEventMode(c), "hasEventMode = false");
        assert_int_equal(f->Reset(c), fmi3OK);
        /* the enumeration controller set through Int64; a label that is not one is refused */
        unsigned vr_controller = vr_of(md, "controller");
        fmi3Int64 external = 1, nonsense = 9;
        assert_int_equal(f->SetInt64(c, &vr_controller, 1, &external, 1), fmi3OK);
        ASSERT_REFUSED(f->SetInt64(c, &vr_controller, 1, &nonsense, 1), "controller = 9");
        assert_int_equal(f->Reset(c), fmi3OK);
        /* the experiment's stop time holds */
        assert_int_equal(f->EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3True, 0.01), fmi3OK);
        assert_int_equal(f->ExitInitializationMode(c), fmi3OK);
        ASSERT_REFUSED(f->DoStep(c, 0.0, 0.02, fmi3True, &e, &t, &r, &reached), "stop time");
        f->FreeInstance(c);
    }
}

int main(int argc, char **argv)
{
    (void)argc;
    snprintf(fmu_directory, sizeof fmu_directory, "%s", argv[0]);
    char *slash = strrchr(fmu_directory, '/');
    if (slash != NULL) *slash = '\0';
    else snprintf(fmu_directory, sizeof fmu_directory, ".");
    strncat(fmu_directory, "/..", sizeof fmu_directory - strlen(fmu_directory) - 1);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_descriptions_validate_against_the_schemas),
        cmocka_unit_test(test_descriptions_are_consistent_with_the_fmi2_ones),
        cmocka_unit_test(test_binary_exports_only_fmi3_functions),
        cmocka_unit_test(test_outputs_are_the_fmi2_fmus_to_the_bit),
        cmocka_unit_test(test_states_replay_bit_for_bit),
        cmocka_unit_test(test_bad_calls_are_refused),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
